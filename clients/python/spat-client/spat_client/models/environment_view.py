from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast






T = TypeVar("T", bound="EnvironmentView")



@_attrs_define
class EnvironmentView:
    """ An environment with its snapshot count.

        Attributes:
            created_at (int): Epoch milliseconds (UTC).
            id (int):
            items (list[str]):
            name (str):
            seed (int): Seed of the environment's removal-time samples (Alg. 5), so replays are exact.
            surfaces (list[str]):
            snapshots (int):
            retired_items (list[str] | Unset): Items retired from the environment: history kept, no longer observed or
                searched.
            retired_surfaces (list[str] | Unset): Surfaces retired from the environment: their history is kept, they are no
                longer
                observed or suggested.
     """

    created_at: int
    id: int
    items: list[str]
    name: str
    seed: int
    surfaces: list[str]
    snapshots: int
    retired_items: list[str] | Unset = UNSET
    retired_surfaces: list[str] | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        created_at = self.created_at

        id = self.id

        items = self.items



        name = self.name

        seed = self.seed

        surfaces = self.surfaces



        snapshots = self.snapshots

        retired_items: list[str] | Unset = UNSET
        if not isinstance(self.retired_items, Unset):
            retired_items = self.retired_items



        retired_surfaces: list[str] | Unset = UNSET
        if not isinstance(self.retired_surfaces, Unset):
            retired_surfaces = self.retired_surfaces




        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "created_at": created_at,
            "id": id,
            "items": items,
            "name": name,
            "seed": seed,
            "surfaces": surfaces,
            "snapshots": snapshots,
        })
        if retired_items is not UNSET:
            field_dict["retired_items"] = retired_items
        if retired_surfaces is not UNSET:
            field_dict["retired_surfaces"] = retired_surfaces

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        created_at = d.pop("created_at")

        id = d.pop("id")

        items = cast(list[str], d.pop("items"))


        name = d.pop("name")

        seed = d.pop("seed")

        surfaces = cast(list[str], d.pop("surfaces"))


        snapshots = d.pop("snapshots")

        retired_items = cast(list[str], d.pop("retired_items", UNSET))


        retired_surfaces = cast(list[str], d.pop("retired_surfaces", UNSET))


        environment_view = cls(
            created_at=created_at,
            id=id,
            items=items,
            name=name,
            seed=seed,
            surfaces=surfaces,
            snapshots=snapshots,
            retired_items=retired_items,
            retired_surfaces=retired_surfaces,
        )


        environment_view.additional_properties = d
        return environment_view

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
