from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast

if TYPE_CHECKING:
  from ..models.named import Named
  from ..models.thesis_item import ThesisItem





T = TypeVar("T", bound="ThesisPlacement")



@_attrs_define
class ThesisPlacement:
    """ The thesis's placement record: the surface by name, the item by name with its pose in
    the surface frame.

        Attributes:
            item (ThesisItem):
            surface (Named):
            seq (int | None | Unset): Order within the session (default: the place in the list).
     """

    item: ThesisItem
    surface: Named
    seq: int | None | Unset = UNSET





    def to_dict(self) -> dict[str, Any]:
        from ..models.named import Named # noqa: PLC0415
        from ..models.thesis_item import ThesisItem # noqa: PLC0415
        item = self.item.to_dict()

        surface = self.surface.to_dict()

        seq: int | None | Unset
        if isinstance(self.seq, Unset):
            seq = UNSET
        else:
            seq = self.seq


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "item": item,
            "surface": surface,
        })
        if seq is not UNSET:
            field_dict["seq"] = seq

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.named import Named # noqa: PLC0415
        from ..models.thesis_item import ThesisItem # noqa: PLC0415
        d = dict(src_dict)
        item = ThesisItem.from_dict(d.pop("item"))




        surface = Named.from_dict(d.pop("surface"))




        def _parse_seq(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        seq = _parse_seq(d.pop("seq", UNSET))


        thesis_placement = cls(
            item=item,
            surface=surface,
            seq=seq,
        )

        return thesis_placement

