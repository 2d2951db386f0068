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
  from ..models.surface_input import SurfaceInput





T = TypeVar("T", bound="RoomInput")



@_attrs_define
class RoomInput:
    """ A room (area) as the thesis writes it.

        Attributes:
            name (str):
            position (Pose): A planar pose: position in metres and heading in radians, relative to a parent frame.
            footprint (Footprint | None | Unset):
            surface (list[SurfaceInput] | Unset):
     """

    name: str
    position: Pose
    footprint: Footprint | None | Unset = UNSET
    surface: list[SurfaceInput] | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.footprint import Footprint # noqa: PLC0415
        from ..models.pose import Pose # noqa: PLC0415
        from ..models.surface_input import SurfaceInput # noqa: PLC0415
        name = self.name

        position = self.position.to_dict()

        footprint: dict[str, Any] | None | Unset
        if isinstance(self.footprint, Unset):
            footprint = UNSET
        elif isinstance(self.footprint, Footprint):
            footprint = self.footprint.to_dict()
        else:
            footprint = self.footprint

        surface: list[dict[str, Any]] | Unset = UNSET
        if not isinstance(self.surface, Unset):
            surface = []
            for surface_item_data in self.surface:
                surface_item = surface_item_data.to_dict()
                surface.append(surface_item)




        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "name": name,
            "position": position,
        })
        if footprint is not UNSET:
            field_dict["footprint"] = footprint
        if surface is not UNSET:
            field_dict["surface"] = surface

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.footprint import Footprint # noqa: PLC0415
        from ..models.pose import Pose # noqa: PLC0415
        from ..models.surface_input import SurfaceInput # noqa: PLC0415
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


        _surface = d.pop("surface", UNSET)
        surface: list[SurfaceInput] | Unset = UNSET
        if _surface is not UNSET:
            surface = []
            for surface_item_data in _surface:
                surface_item = SurfaceInput.from_dict(surface_item_data)



                surface.append(surface_item)


        room_input = cls(
            name=name,
            position=position,
            footprint=footprint,
            surface=surface,
        )


        room_input.additional_properties = d
        return room_input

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
