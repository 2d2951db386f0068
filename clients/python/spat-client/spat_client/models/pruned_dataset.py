from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast

if TYPE_CHECKING:
  from ..models.reference import Reference





T = TypeVar("T", bound="PrunedDataset")



@_attrs_define
class PrunedDataset:
    """ A pruned dataset, without its points.

        Attributes:
            item (str):
            key (str):
            n (int):
            reference (Reference): A reference frame: a surface by name, a POI by type, or an item by type.
            reason (None | str | Unset):
     """

    item: str
    key: str
    n: int
    reference: Reference
    reason: None | str | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.reference import Reference # noqa: PLC0415
        item = self.item

        key = self.key

        n = self.n

        reference = self.reference.to_dict()

        reason: None | str | Unset
        if isinstance(self.reason, Unset):
            reason = UNSET
        else:
            reason = self.reason


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "item": item,
            "key": key,
            "n": n,
            "reference": reference,
        })
        if reason is not UNSET:
            field_dict["reason"] = reason

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.reference import Reference # noqa: PLC0415
        d = dict(src_dict)
        item = d.pop("item")

        key = d.pop("key")

        n = d.pop("n")

        reference = Reference.from_dict(d.pop("reference"))




        def _parse_reason(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        reason = _parse_reason(d.pop("reason", UNSET))


        pruned_dataset = cls(
            item=item,
            key=key,
            n=n,
            reference=reference,
            reason=reason,
        )


        pruned_dataset.additional_properties = d
        return pruned_dataset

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
