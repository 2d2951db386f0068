from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast
import datetime

if TYPE_CHECKING:
  from ..models.sweep_surface import SweepSurface





T = TypeVar("T", bound="SweepInput")



@_attrs_define
class SweepInput:
    """ What a robot saw on each surface it looked at, at one time.

        Attributes:
            surfaces (list[SweepSurface]): One entry per surface looked at (items may be empty: seen empty).
            learn (bool | None | Unset): `false`: only track (update last-seen times and presence, not μ or the counts; the
                thesis's test phase). Default `true`; a surface's own `learn` overrides it.
            observed_at (datetime.datetime | int | None | Unset):
     """

    surfaces: list[SweepSurface]
    learn: bool | None | Unset = UNSET
    observed_at: datetime.datetime | int | None | Unset = UNSET





    def to_dict(self) -> dict[str, Any]:
        from ..models.sweep_surface import SweepSurface # noqa: PLC0415
        surfaces = []
        for surfaces_item_data in self.surfaces:
            surfaces_item = surfaces_item_data.to_dict()
            surfaces.append(surfaces_item)



        learn: bool | None | Unset
        if isinstance(self.learn, Unset):
            learn = UNSET
        else:
            learn = self.learn

        observed_at: int | None | str | Unset
        if isinstance(self.observed_at, Unset):
            observed_at = UNSET
        elif isinstance(self.observed_at, datetime.datetime):
            observed_at = self.observed_at.isoformat()
        else:
            observed_at = self.observed_at


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "surfaces": surfaces,
        })
        if learn is not UNSET:
            field_dict["learn"] = learn
        if observed_at is not UNSET:
            field_dict["observed_at"] = observed_at

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.sweep_surface import SweepSurface # noqa: PLC0415
        d = dict(src_dict)
        surfaces = []
        _surfaces = d.pop("surfaces")
        for surfaces_item_data in (_surfaces):
            surfaces_item = SweepSurface.from_dict(surfaces_item_data)



            surfaces.append(surfaces_item)


        def _parse_learn(data: object) -> bool | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(bool | None | Unset, data)

        learn = _parse_learn(d.pop("learn", UNSET))


        def _parse_observed_at(data: object) -> datetime.datetime | int | None | Unset:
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

        observed_at = _parse_observed_at(d.pop("observed_at", UNSET))


        sweep_input = cls(
            surfaces=surfaces,
            learn=learn,
            observed_at=observed_at,
        )

        return sweep_input

