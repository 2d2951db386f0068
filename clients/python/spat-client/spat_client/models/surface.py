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
  from ..models.poi import Poi
  from ..models.pose import Pose





T = TypeVar("T", bound="Surface")



@_attrs_define
class Surface:
    """ A placement location (a counter top, a table).

        Attributes:
            footprint (Footprint): Extent of a surface or POI, centred on its frame's origin: `width` along x, `depth` along
                y.
            name (str): Unique within the configuration, e.g. `"Dining Table"`.
            position (Pose): A planar pose: position in metres and heading in radians, relative to a parent frame.
            footprint_defaulted (bool | Unset): True when the world gave no footprint and `footprint` is the service's
                default
                (the thesis's world JSON, §4.2.2, has none); left out when false.
            poi (list[Poi] | Unset):
     """

    footprint: Footprint
    name: str
    position: Pose
    footprint_defaulted: bool | Unset = UNSET
    poi: list[Poi] | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.footprint import Footprint # noqa: PLC0415
        from ..models.poi import Poi # noqa: PLC0415
        from ..models.pose import Pose # noqa: PLC0415
        footprint = self.footprint.to_dict()

        name = self.name

        position = self.position.to_dict()

        footprint_defaulted = self.footprint_defaulted

        poi: list[dict[str, Any]] | Unset = UNSET
        if not isinstance(self.poi, Unset):
            poi = []
            for poi_item_data in self.poi:
                poi_item = poi_item_data.to_dict()
                poi.append(poi_item)




        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "footprint": footprint,
            "name": name,
            "position": position,
        })
        if footprint_defaulted is not UNSET:
            field_dict["footprint_defaulted"] = footprint_defaulted
        if poi is not UNSET:
            field_dict["poi"] = poi

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.footprint import Footprint # noqa: PLC0415
        from ..models.poi import Poi # noqa: PLC0415
        from ..models.pose import Pose # noqa: PLC0415
        d = dict(src_dict)
        footprint = Footprint.from_dict(d.pop("footprint"))




        name = d.pop("name")

        position = Pose.from_dict(d.pop("position"))




        footprint_defaulted = d.pop("footprint_defaulted", UNSET)

        _poi = d.pop("poi", UNSET)
        poi: list[Poi] | Unset = UNSET
        if _poi is not UNSET:
            poi = []
            for poi_item_data in _poi:
                poi_item = Poi.from_dict(poi_item_data)



                poi.append(poi_item)


        surface = cls(
            footprint=footprint,
            name=name,
            position=position,
            footprint_defaulted=footprint_defaulted,
            poi=poi,
        )


        surface.additional_properties = d
        return surface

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
