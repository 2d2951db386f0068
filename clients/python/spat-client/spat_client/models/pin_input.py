from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast

if TYPE_CHECKING:
  from ..models.reference import Reference





T = TypeVar("T", bound="PinInput")



@_attrs_define
class PinInput:
    """ A preferred hypothesis for an item (thesis §8.3).

        Attributes:
            reference (Reference): A reference frame: a surface by name, a POI by type, or an item by type.
     """

    reference: Reference





    def to_dict(self) -> dict[str, Any]:
        from ..models.reference import Reference # noqa: PLC0415
        reference = self.reference.to_dict()


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "reference": reference,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.reference import Reference # noqa: PLC0415
        d = dict(src_dict)
        reference = Reference.from_dict(d.pop("reference"))




        pin_input = cls(
            reference=reference,
        )

        return pin_input

