from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast

if TYPE_CHECKING:
  from ..models.layout import Layout
  from ..models.place_request_items import PlaceRequestItems
  from ..models.reference import Reference





T = TypeVar("T", bound="PlaceRequest")



@_attrs_define
class PlaceRequest:
    """ Eq. 5.1: where to put `item` given what is present.

        Attributes:
            item (str):
            alpha (float | None | Unset):
            configuration_id (int | None | Unset): A configuration of the task's world.
            delta (float | None | Unset):
            items (PlaceRequestItems | Unset): World-frame poses of items present, by item type.
            layout (Layout | None | Unset):
            present (list[Reference] | None | Unset): References present (surfaces, POI types, item types). Default:
                everything in the
                world given below, or every reference when no world is given.
            samples (int | Unset): Poses to sample from the chosen Gaussian (0–1000), for a collision-free spot.
            seed (int | Unset):
            version (int | None | Unset):
     """

    item: str
    alpha: float | None | Unset = UNSET
    configuration_id: int | None | Unset = UNSET
    delta: float | None | Unset = UNSET
    items: PlaceRequestItems | Unset = UNSET
    layout: Layout | None | Unset = UNSET
    present: list[Reference] | None | Unset = UNSET
    samples: int | Unset = UNSET
    seed: int | Unset = UNSET
    version: int | None | Unset = UNSET





    def to_dict(self) -> dict[str, Any]:
        from ..models.layout import Layout # noqa: PLC0415
        from ..models.place_request_items import PlaceRequestItems # noqa: PLC0415
        from ..models.reference import Reference # noqa: PLC0415
        item = self.item

        alpha: float | None | Unset
        if isinstance(self.alpha, Unset):
            alpha = UNSET
        else:
            alpha = self.alpha

        configuration_id: int | None | Unset
        if isinstance(self.configuration_id, Unset):
            configuration_id = UNSET
        else:
            configuration_id = self.configuration_id

        delta: float | None | Unset
        if isinstance(self.delta, Unset):
            delta = UNSET
        else:
            delta = self.delta

        items: dict[str, Any] | Unset = UNSET
        if not isinstance(self.items, Unset):
            items = self.items.to_dict()

        layout: dict[str, Any] | None | Unset
        if isinstance(self.layout, Unset):
            layout = UNSET
        elif isinstance(self.layout, Layout):
            layout = self.layout.to_dict()
        else:
            layout = self.layout

        present: list[dict[str, Any]] | None | Unset
        if isinstance(self.present, Unset):
            present = UNSET
        elif isinstance(self.present, list):
            present = []
            for present_type_0_item_data in self.present:
                present_type_0_item = present_type_0_item_data.to_dict()
                present.append(present_type_0_item)


        else:
            present = self.present

        samples = self.samples

        seed = self.seed

        version: int | None | Unset
        if isinstance(self.version, Unset):
            version = UNSET
        else:
            version = self.version


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "item": item,
        })
        if alpha is not UNSET:
            field_dict["alpha"] = alpha
        if configuration_id is not UNSET:
            field_dict["configuration_id"] = configuration_id
        if delta is not UNSET:
            field_dict["delta"] = delta
        if items is not UNSET:
            field_dict["items"] = items
        if layout is not UNSET:
            field_dict["layout"] = layout
        if present is not UNSET:
            field_dict["present"] = present
        if samples is not UNSET:
            field_dict["samples"] = samples
        if seed is not UNSET:
            field_dict["seed"] = seed
        if version is not UNSET:
            field_dict["version"] = version

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.layout import Layout # noqa: PLC0415
        from ..models.place_request_items import PlaceRequestItems # noqa: PLC0415
        from ..models.reference import Reference # noqa: PLC0415
        d = dict(src_dict)
        item = d.pop("item")

        def _parse_alpha(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        alpha = _parse_alpha(d.pop("alpha", UNSET))


        def _parse_configuration_id(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        configuration_id = _parse_configuration_id(d.pop("configuration_id", UNSET))


        def _parse_delta(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        delta = _parse_delta(d.pop("delta", UNSET))


        _items = d.pop("items", UNSET)
        items: PlaceRequestItems | Unset
        if isinstance(_items,  Unset):
            items = UNSET
        else:
            items = PlaceRequestItems.from_dict(_items)




        def _parse_layout(data: object) -> Layout | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                layout_type_0 = Layout.from_dict(data)



                return layout_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(Layout | None | Unset, data)

        layout = _parse_layout(d.pop("layout", UNSET))


        def _parse_present(data: object) -> list[Reference] | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                present_type_0 = []
                _present_type_0 = data
                for present_type_0_item_data in (_present_type_0):
                    present_type_0_item = Reference.from_dict(present_type_0_item_data)



                    present_type_0.append(present_type_0_item)

                return present_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(list[Reference] | None | Unset, data)

        present = _parse_present(d.pop("present", UNSET))


        samples = d.pop("samples", UNSET)

        seed = d.pop("seed", UNSET)

        def _parse_version(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        version = _parse_version(d.pop("version", UNSET))


        place_request = cls(
            item=item,
            alpha=alpha,
            configuration_id=configuration_id,
            delta=delta,
            items=items,
            layout=layout,
            present=present,
            samples=samples,
            seed=seed,
            version=version,
        )

        return place_request

