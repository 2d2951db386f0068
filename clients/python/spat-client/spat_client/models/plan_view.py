from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..models.plan_strategy import PlanStrategy
from ..types import UNSET, Unset
from typing import cast

if TYPE_CHECKING:
  from ..models.grounded_step import GroundedStep
  from ..models.plan import Plan





T = TypeVar("T", bound="PlanView")



@_attrs_define
class PlanView:
    """ 
        Attributes:
            plan (Plan): An execution order.
            strategy (PlanStrategy): Which planner orders the steps.
            task_id (int):
            version (int):
            grounded (list[GroundedStep] | None | Unset): The steps in the world frame, when a configuration or layout was
                given.
     """

    plan: Plan
    strategy: PlanStrategy
    task_id: int
    version: int
    grounded: list[GroundedStep] | None | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.grounded_step import GroundedStep # noqa: PLC0415
        from ..models.plan import Plan # noqa: PLC0415
        plan = self.plan.to_dict()

        strategy = self.strategy.value

        task_id = self.task_id

        version = self.version

        grounded: list[dict[str, Any]] | None | Unset
        if isinstance(self.grounded, Unset):
            grounded = UNSET
        elif isinstance(self.grounded, list):
            grounded = []
            for grounded_type_0_item_data in self.grounded:
                grounded_type_0_item = grounded_type_0_item_data.to_dict()
                grounded.append(grounded_type_0_item)


        else:
            grounded = self.grounded


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "plan": plan,
            "strategy": strategy,
            "task_id": task_id,
            "version": version,
        })
        if grounded is not UNSET:
            field_dict["grounded"] = grounded

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.grounded_step import GroundedStep # noqa: PLC0415
        from ..models.plan import Plan # noqa: PLC0415
        d = dict(src_dict)
        plan = Plan.from_dict(d.pop("plan"))




        strategy = PlanStrategy(d.pop("strategy"))




        task_id = d.pop("task_id")

        version = d.pop("version")

        def _parse_grounded(data: object) -> list[GroundedStep] | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                grounded_type_0 = []
                _grounded_type_0 = data
                for grounded_type_0_item_data in (_grounded_type_0):
                    grounded_type_0_item = GroundedStep.from_dict(grounded_type_0_item_data)



                    grounded_type_0.append(grounded_type_0_item)

                return grounded_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(list[GroundedStep] | None | Unset, data)

        grounded = _parse_grounded(d.pop("grounded", UNSET))


        plan_view = cls(
            plan=plan,
            strategy=strategy,
            task_id=task_id,
            version=version,
            grounded=grounded,
        )


        plan_view.additional_properties = d
        return plan_view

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
