from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast

if TYPE_CHECKING:
  from ..models.reference import Reference





T = TypeVar("T", bound="HypothesisBrief")



@_attrs_define
class HypothesisBrief:
    """ One hypothesis, briefly.

        Attributes:
            item (str):
            k (int):
            key (str): `item|reference`.
            phi (float):
            pi (float):
            rank (int): Position among the item's models by Φ, 1 = best.
            reference (Reference): A reference frame: a surface by name, a POI by type, or an item by type.
            valid (bool):
     """

    item: str
    k: int
    key: str
    phi: float
    pi: float
    rank: int
    reference: Reference
    valid: bool
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.reference import Reference # noqa: PLC0415
        item = self.item

        k = self.k

        key = self.key

        phi = self.phi

        pi = self.pi

        rank = self.rank

        reference = self.reference.to_dict()

        valid = self.valid


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "item": item,
            "k": k,
            "key": key,
            "phi": phi,
            "pi": pi,
            "rank": rank,
            "reference": reference,
            "valid": valid,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.reference import Reference # noqa: PLC0415
        d = dict(src_dict)
        item = d.pop("item")

        k = d.pop("k")

        key = d.pop("key")

        phi = d.pop("phi")

        pi = d.pop("pi")

        rank = d.pop("rank")

        reference = Reference.from_dict(d.pop("reference"))




        valid = d.pop("valid")

        hypothesis_brief = cls(
            item=item,
            k=k,
            key=key,
            phi=phi,
            pi=pi,
            rank=rank,
            reference=reference,
            valid=valid,
        )


        hypothesis_brief.additional_properties = d
        return hypothesis_brief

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
