from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast

if TYPE_CHECKING:
  from ..models.footprint import Footprint
  from ..models.pose import Pose





T = TypeVar("T", bound="PoiInput")



@_attrs_define
class PoiInput:
    """ A point of interest as the thesis writes it (`name`, `position`); `type` and
    `footprint` are optional.

        Attributes:
            name (str):
            position (Pose): A planar pose: position in metres and heading in radians, relative to a parent frame.
            footprint (Footprint | None | Unset):
            footprint_defaulted (bool | Unset): As `GET` returns it: true when the footprint is the default because the
                world gave
                none. Posted back with the default footprint (or none) it keeps that meaning; with
                any other footprint it is refused as a contradiction.
            type_ (None | str | Unset): The POI type datasets are built over (default `poi`).
     """

    name: str
    position: Pose
    footprint: Footprint | None | Unset = UNSET
    footprint_defaulted: bool | Unset = UNSET
    type_: None | str | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.footprint import Footprint # noqa: PLC0415
        from ..models.pose import Pose # noqa: PLC0415
        name = self.name

        position = self.position.to_dict()

        footprint: dict[str, Any] | None | Unset
        if isinstance(self.footprint, Unset):
            footprint = UNSET
        elif isinstance(self.footprint, Footprint):
            footprint = self.footprint.to_dict()
        else:
            footprint = self.footprint

        footprint_defaulted = self.footprint_defaulted

        type_: None | str | Unset
        if isinstance(self.type_, Unset):
            type_ = UNSET
        else:
            type_ = self.type_


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "name": name,
            "position": position,
        })
        if footprint is not UNSET:
            field_dict["footprint"] = footprint
        if footprint_defaulted is not UNSET:
            field_dict["footprint_defaulted"] = footprint_defaulted
        if type_ is not UNSET:
            field_dict["type"] = type_

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.footprint import Footprint # noqa: PLC0415
        from ..models.pose import Pose # noqa: PLC0415
        d = dict(src_dict)
        name = d.pop("name")

        position = Pose.from_dict(d.pop("position"))




        def _parse_footprint(data: object) -> Footprint | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                footprint_type_0 = Footprint.from_dict(data)



                return footprint_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(Footprint | None | Unset, data)

        footprint = _parse_footprint(d.pop("footprint", UNSET))


        footprint_defaulted = d.pop("footprint_defaulted", UNSET)

        def _parse_type_(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        type_ = _parse_type_(d.pop("type", UNSET))


        poi_input = cls(
            name=name,
            position=position,
            footprint=footprint,
            footprint_defaulted=footprint_defaulted,
            type_=type_,
        )


        poi_input.additional_properties = d
        return poi_input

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
