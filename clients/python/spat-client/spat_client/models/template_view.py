from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast

if TYPE_CHECKING:
  from ..models.dataset_selection import DatasetSelection
  from ..models.failed_dataset import FailedDataset
  from ..models.learn_params import LearnParams
  from ..models.model import Model
  from ..models.pin import Pin
  from ..models.plans import Plans
  from ..models.pruned_dataset import PrunedDataset





T = TypeVar("T", bound="TemplateView")



@_attrs_define
class TemplateView:
    """ A template version: every model sorted by Φ then π, both plans, the pins.

        Attributes:
            code_version (str): The code that trained the version: `spat <crate version>`, with the git commit when
                the build had one.
            duration_ms (int):
            failed (list[FailedDataset]):
            items (list[str]):
            k_selection (list[DatasetSelection]): How K was chosen for every trained dataset: method, K and the score of
                each K tried.
            models (list[Model]): With `valid=true`, only the valid hypotheses, best first.
            params (LearnParams): Parameters of dataset generation (Alg. 2), EM (§2.4), the choice of K (Alg. 1 or a
                noise-aware method), ranking (Eq. 5.2, 6.1) and validity (π ≤ δ). Every field has a
                default; JSON may give any subset.
            pins (list[Pin]):
            placements (int): Placements the training saw.
            plans (Plans): Greedy and optimal plans of a template with default options.
            pruned (list[PrunedDataset]):
            task_id (int):
            trained_at (int): Epoch milliseconds (UTC).
            version (int):
            watermark (int): Largest placement id the training saw.
     """

    code_version: str
    duration_ms: int
    failed: list[FailedDataset]
    items: list[str]
    k_selection: list[DatasetSelection]
    models: list[Model]
    params: LearnParams
    pins: list[Pin]
    placements: int
    plans: Plans
    pruned: list[PrunedDataset]
    task_id: int
    trained_at: int
    version: int
    watermark: int
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.dataset_selection import DatasetSelection # noqa: PLC0415
        from ..models.failed_dataset import FailedDataset # noqa: PLC0415
        from ..models.learn_params import LearnParams # noqa: PLC0415
        from ..models.model import Model # noqa: PLC0415
        from ..models.pin import Pin # noqa: PLC0415
        from ..models.plans import Plans # noqa: PLC0415
        from ..models.pruned_dataset import PrunedDataset # noqa: PLC0415
        code_version = self.code_version

        duration_ms = self.duration_ms

        failed = []
        for failed_item_data in self.failed:
            failed_item = failed_item_data.to_dict()
            failed.append(failed_item)



        items = self.items



        k_selection = []
        for k_selection_item_data in self.k_selection:
            k_selection_item = k_selection_item_data.to_dict()
            k_selection.append(k_selection_item)



        models = []
        for models_item_data in self.models:
            models_item = models_item_data.to_dict()
            models.append(models_item)



        params = self.params.to_dict()

        pins = []
        for pins_item_data in self.pins:
            pins_item = pins_item_data.to_dict()
            pins.append(pins_item)



        placements = self.placements

        plans = self.plans.to_dict()

        pruned = []
        for pruned_item_data in self.pruned:
            pruned_item = pruned_item_data.to_dict()
            pruned.append(pruned_item)



        task_id = self.task_id

        trained_at = self.trained_at

        version = self.version

        watermark = self.watermark


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "code_version": code_version,
            "duration_ms": duration_ms,
            "failed": failed,
            "items": items,
            "k_selection": k_selection,
            "models": models,
            "params": params,
            "pins": pins,
            "placements": placements,
            "plans": plans,
            "pruned": pruned,
            "task_id": task_id,
            "trained_at": trained_at,
            "version": version,
            "watermark": watermark,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.dataset_selection import DatasetSelection # noqa: PLC0415
        from ..models.failed_dataset import FailedDataset # noqa: PLC0415
        from ..models.learn_params import LearnParams # noqa: PLC0415
        from ..models.model import Model # noqa: PLC0415
        from ..models.pin import Pin # noqa: PLC0415
        from ..models.plans import Plans # noqa: PLC0415
        from ..models.pruned_dataset import PrunedDataset # noqa: PLC0415
        d = dict(src_dict)
        code_version = d.pop("code_version")

        duration_ms = d.pop("duration_ms")

        failed = []
        _failed = d.pop("failed")
        for failed_item_data in (_failed):
            failed_item = FailedDataset.from_dict(failed_item_data)



            failed.append(failed_item)


        items = cast(list[str], d.pop("items"))


        k_selection = []
        _k_selection = d.pop("k_selection")
        for k_selection_item_data in (_k_selection):
            k_selection_item = DatasetSelection.from_dict(k_selection_item_data)



            k_selection.append(k_selection_item)


        models = []
        _models = d.pop("models")
        for models_item_data in (_models):
            models_item = Model.from_dict(models_item_data)



            models.append(models_item)


        params = LearnParams.from_dict(d.pop("params"))




        pins = []
        _pins = d.pop("pins")
        for pins_item_data in (_pins):
            pins_item = Pin.from_dict(pins_item_data)



            pins.append(pins_item)


        placements = d.pop("placements")

        plans = Plans.from_dict(d.pop("plans"))




        pruned = []
        _pruned = d.pop("pruned")
        for pruned_item_data in (_pruned):
            pruned_item = PrunedDataset.from_dict(pruned_item_data)



            pruned.append(pruned_item)


        task_id = d.pop("task_id")

        trained_at = d.pop("trained_at")

        version = d.pop("version")

        watermark = d.pop("watermark")

        template_view = cls(
            code_version=code_version,
            duration_ms=duration_ms,
            failed=failed,
            items=items,
            k_selection=k_selection,
            models=models,
            params=params,
            pins=pins,
            placements=placements,
            plans=plans,
            pruned=pruned,
            task_id=task_id,
            trained_at=trained_at,
            version=version,
            watermark=watermark,
        )


        template_view.additional_properties = d
        return template_view

    @property
    def additional_keys(self) -> list[str]:
        return list(self.additional_properties.keys())

    def __getitem__(self, key: str) -> Any:
        return self.additional_properties[key]

    def __setitem__(self, key: str, value: Any) -> None:
        self.additional_properties[key] = value

    def __delitem__(self, key: str) -> None:
        del self.additional_properties[key]

    def __contains__(self, key: str) -> bool:
        return key in self.additional_properties
