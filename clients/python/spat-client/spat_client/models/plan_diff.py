from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast






T = TypeVar("T", bound="PlanDiff")



@_attrs_define
class PlanDiff:
    """ One plan in both versions, as `item|reference` steps.

        Attributes:
            from_ (list[str]):
            same (bool): Same steps in the same order.
            to (list[str]):
            first_difference (int | None | Unset): Index of the first step that differs (absent when the plans are the
                same).
     """

    from_: list[str]
    same: bool
    to: list[str]
    first_difference: int | None | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from_ = self.from_



        same = self.same

        to = self.to



        first_difference: int | None | Unset
        if isinstance(self.first_difference, Unset):
            first_difference = UNSET
        else:
            first_difference = self.first_difference


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "from": from_,
            "same": same,
            "to": to,
        })
        if first_difference is not UNSET:
            field_dict["first_difference"] = first_difference

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        from_ = cast(list[str], d.pop("from"))


        same = d.pop("same")

        to = cast(list[str], d.pop("to"))


        def _parse_first_difference(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        first_difference = _parse_first_difference(d.pop("first_difference", UNSET))


        plan_diff = cls(
            from_=from_,
            same=same,
            to=to,
            first_difference=first_difference,
        )


        plan_diff.additional_properties = d
        return plan_diff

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
