from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast
import datetime






T = TypeVar("T", bound="MoveInput")



@_attrs_define
class MoveInput:
    """ The robot moved an item itself.

        Attributes:
            from_ (str): The surface it took the item from.
            item (str):
            to (str): The surface it put the item on.
            at (datetime.datetime | int | None | Unset):
     """

    from_: str
    item: str
    to: str
    at: datetime.datetime | int | None | Unset = UNSET





    def to_dict(self) -> dict[str, Any]:
        from_ = self.from_

        item = self.item

        to = self.to

        at: int | None | str | Unset
        if isinstance(self.at, Unset):
            at = UNSET
        elif isinstance(self.at, datetime.datetime):
            at = self.at.isoformat()
        else:
            at = self.at


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "from": from_,
            "item": item,
            "to": to,
        })
        if at is not UNSET:
            field_dict["at"] = at

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        from_ = d.pop("from")

        item = d.pop("item")

        to = d.pop("to")

        def _parse_at(data: object) -> datetime.datetime | int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, str):
                    raise TypeError()
                componentsschemas_time_input_type_1 = datetime.datetime.fromisoformat(data)



                return componentsschemas_time_input_type_1
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(datetime.datetime | int | None | Unset, data)

        at = _parse_at(d.pop("at", UNSET))


        move_input = cls(
            from_=from_,
            item=item,
            to=to,
            at=at,
        )

        return move_input

