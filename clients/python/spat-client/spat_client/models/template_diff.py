from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast

if TYPE_CHECKING:
  from ..models.hypothesis_brief import HypothesisBrief
  from ..models.hypothesis_change import HypothesisChange
  from ..models.param_change import ParamChange
  from ..models.plan_diff import PlanDiff





T = TypeVar("T", bound="TemplateDiff")



@_attrs_define
class TemplateDiff:
    """ The difference between two versions of a task's template.

        Attributes:
            added (list[HypothesisBrief]): Hypotheses only `to` has.
            changed (list[HypothesisChange]): Hypotheses in both whose rank, π, Φ, K or validity changed, by key.
            from_ (int):
            greedy_plan (PlanDiff): One plan in both versions, as `item|reference` steps.
            optimal_plan (PlanDiff): One plan in both versions, as `item|reference` steps.
            params (list[ParamChange]):
            removed (list[HypothesisBrief]): Hypotheses only `from` has.
            task_id (int):
            to (int):
     """

    added: list[HypothesisBrief]
    changed: list[HypothesisChange]
    from_: int
    greedy_plan: PlanDiff
    optimal_plan: PlanDiff
    params: list[ParamChange]
    removed: list[HypothesisBrief]
    task_id: int
    to: int
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.hypothesis_brief import HypothesisBrief # noqa: PLC0415
        from ..models.hypothesis_change import HypothesisChange # noqa: PLC0415
        from ..models.param_change import ParamChange # noqa: PLC0415
        from ..models.plan_diff import PlanDiff # noqa: PLC0415
        added = []
        for added_item_data in self.added:
            added_item = added_item_data.to_dict()
            added.append(added_item)



        changed = []
        for changed_item_data in self.changed:
            changed_item = changed_item_data.to_dict()
            changed.append(changed_item)



        from_ = self.from_

        greedy_plan = self.greedy_plan.to_dict()

        optimal_plan = self.optimal_plan.to_dict()

        params = []
        for params_item_data in self.params:
            params_item = params_item_data.to_dict()
            params.append(params_item)



        removed = []
        for removed_item_data in self.removed:
            removed_item = removed_item_data.to_dict()
            removed.append(removed_item)



        task_id = self.task_id

        to = self.to


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "added": added,
            "changed": changed,
            "from": from_,
            "greedy_plan": greedy_plan,
            "optimal_plan": optimal_plan,
            "params": params,
            "removed": removed,
            "task_id": task_id,
            "to": to,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.hypothesis_brief import HypothesisBrief # noqa: PLC0415
        from ..models.hypothesis_change import HypothesisChange # noqa: PLC0415
        from ..models.param_change import ParamChange # noqa: PLC0415
        from ..models.plan_diff import PlanDiff # noqa: PLC0415
        d = dict(src_dict)
        added = []
        _added = d.pop("added")
        for added_item_data in (_added):
            added_item = HypothesisBrief.from_dict(added_item_data)



            added.append(added_item)


        changed = []
        _changed = d.pop("changed")
        for changed_item_data in (_changed):
            changed_item = HypothesisChange.from_dict(changed_item_data)



            changed.append(changed_item)


        from_ = d.pop("from")

        greedy_plan = PlanDiff.from_dict(d.pop("greedy_plan"))




        optimal_plan = PlanDiff.from_dict(d.pop("optimal_plan"))




        params = []
        _params = d.pop("params")
        for params_item_data in (_params):
            params_item = ParamChange.from_dict(params_item_data)



            params.append(params_item)


        removed = []
        _removed = d.pop("removed")
        for removed_item_data in (_removed):
            removed_item = HypothesisBrief.from_dict(removed_item_data)



            removed.append(removed_item)


        task_id = d.pop("task_id")

        to = d.pop("to")

        template_diff = cls(
            added=added,
            changed=changed,
            from_=from_,
            greedy_plan=greedy_plan,
            optimal_plan=optimal_plan,
            params=params,
            removed=removed,
            task_id=task_id,
            to=to,
        )


        template_diff.additional_properties = d
        return template_diff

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
