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





T = TypeVar("T", bound="Poi")



@_attrs_define
class Poi:
    """ A point of interest on a surface (a chair at a table, a burner on a stove).

        Attributes:
            footprint (Footprint): Extent of a surface or POI, centred on its frame's origin: `width` along x, `depth` along
                y.
            name (str): Unique within the configuration, e.g. `"Chair 2"`.
            position (Pose): A planar pose: position in metres and heading in radians, relative to a parent frame.
            type_ (str): The POI type datasets are built over, e.g. `"Chair"` (thesis Alg. 2 lines 11–15).
            footprint_defaulted (bool | Unset): True when the world gave no footprint and `footprint` is the service's
                default
                (the thesis's world JSON, §4.2.2, has none); left out when false.
     """

    footprint: Footprint
    name: str
    position: Pose
    type_: str
    footprint_defaulted: bool | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.footprint import Footprint # noqa: PLC0415
        from ..models.pose import Pose # noqa: PLC0415
        footprint = self.footprint.to_dict()

        name = self.name

        position = self.position.to_dict()

        type_ = self.type_

        footprint_defaulted = self.footprint_defaulted


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "footprint": footprint,
            "name": name,
            "position": position,
            "type": type_,
        })
        if footprint_defaulted is not UNSET:
            field_dict["footprint_defaulted"] = footprint_defaulted

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.footprint import Footprint # noqa: PLC0415
        from ..models.pose import Pose # noqa: PLC0415
        d = dict(src_dict)
        footprint = Footprint.from_dict(d.pop("footprint"))




        name = d.pop("name")

        position = Pose.from_dict(d.pop("position"))




        type_ = d.pop("type")

        footprint_defaulted = d.pop("footprint_defaulted", UNSET)

        poi = cls(
            footprint=footprint,
            name=name,
            position=position,
            type_=type_,
            footprint_defaulted=footprint_defaulted,
        )


        poi.additional_properties = d
        return poi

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
