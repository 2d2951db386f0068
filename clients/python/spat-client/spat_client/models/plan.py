from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..models.plan_kind import PlanKind
from ..types import UNSET, Unset
from typing import cast

if TYPE_CHECKING:
  from ..models.plan_step import PlanStep





T = TypeVar("T", bound="Plan")



@_attrs_define
class Plan:
    """ An execution order.

        Attributes:
            complete (bool): Every placeable item is placed.
            cost (float): Σ of the ranking the planner minimises (π for greedy, Φ for optimal).
            kind (PlanKind): Which planner made a plan.
            steps (list[PlanStep]):
            total_phi (float):
            total_pi (float):
            unplaced (list[str]): Items no model can place (no model at all, or references never available).
            used_all_models (bool): Valid models could not place every item, so all models were used.
            note (None | str | Unset):
     """

    complete: bool
    cost: float
    kind: PlanKind
    steps: list[PlanStep]
    total_phi: float
    total_pi: float
    unplaced: list[str]
    used_all_models: bool
    note: None | str | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.plan_step import PlanStep # noqa: PLC0415
        complete = self.complete

        cost = self.cost

        kind = self.kind.value

        steps = []
        for steps_item_data in self.steps:
            steps_item = steps_item_data.to_dict()
            steps.append(steps_item)



        total_phi = self.total_phi

        total_pi = self.total_pi

        unplaced = self.unplaced



        used_all_models = self.used_all_models

        note: None | str | Unset
        if isinstance(self.note, Unset):
            note = UNSET
        else:
            note = self.note


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "complete": complete,
            "cost": cost,
            "kind": kind,
            "steps": steps,
            "total_phi": total_phi,
            "total_pi": total_pi,
            "unplaced": unplaced,
            "used_all_models": used_all_models,
        })
        if note is not UNSET:
            field_dict["note"] = note

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.plan_step import PlanStep # noqa: PLC0415
        d = dict(src_dict)
        complete = d.pop("complete")

        cost = d.pop("cost")

        kind = PlanKind(d.pop("kind"))




        steps = []
        _steps = d.pop("steps")
        for steps_item_data in (_steps):
            steps_item = PlanStep.from_dict(steps_item_data)



            steps.append(steps_item)


        total_phi = d.pop("total_phi")

        total_pi = d.pop("total_pi")

        unplaced = cast(list[str], d.pop("unplaced"))


        used_all_models = d.pop("used_all_models")

        def _parse_note(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        note = _parse_note(d.pop("note", UNSET))


        plan = cls(
            complete=complete,
            cost=cost,
            kind=kind,
            steps=steps,
            total_phi=total_phi,
            total_pi=total_pi,
            unplaced=unplaced,
            used_all_models=used_all_models,
            note=note,
        )


        plan.additional_properties = d
        return plan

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
