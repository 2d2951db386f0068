from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast

if TYPE_CHECKING:
  from ..models.curve_point import CurvePoint





T = TypeVar("T", bound="Curve")



@_attrs_define
class Curve:
    """ P(t) of one pair over a window (thesis Fig. 7.1).

        Attributes:
            item (str):
            last_seen (int):
            points (list[CurvePoint]):
            surface (str):
            mu (float | None | Unset):
     """

    item: str
    last_seen: int
    points: list[CurvePoint]
    surface: str
    mu: float | None | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.curve_point import CurvePoint # noqa: PLC0415
        item = self.item

        last_seen = self.last_seen

        points = []
        for points_item_data in self.points:
            points_item = points_item_data.to_dict()
            points.append(points_item)



        surface = self.surface

        mu: float | None | Unset
        if isinstance(self.mu, Unset):
            mu = UNSET
        else:
            mu = self.mu


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "item": item,
            "last_seen": last_seen,
            "points": points,
            "surface": surface,
        })
        if mu is not UNSET:
            field_dict["mu"] = mu

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.curve_point import CurvePoint # noqa: PLC0415
        d = dict(src_dict)
        item = d.pop("item")

        last_seen = d.pop("last_seen")

        points = []
        _points = d.pop("points")
        for points_item_data in (_points):
            points_item = CurvePoint.from_dict(points_item_data)



            points.append(points_item)


        surface = d.pop("surface")

        def _parse_mu(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        mu = _parse_mu(d.pop("mu", UNSET))


        curve = cls(
            item=item,
            last_seen=last_seen,
            points=points,
            surface=surface,
            mu=mu,
        )


        curve.additional_properties = d
        return curve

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
