from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..models.strategy import Strategy
from ..types import UNSET, Unset
from typing import cast

if TYPE_CHECKING:
  from ..models.ranked_surface import RankedSurface





T = TypeVar("T", bound="Suggestion")



@_attrs_define
class Suggestion:
    """ A ranked answer to "where is `item` at `at`?".

        Attributes:
            at (int):
            item (str):
            ranked (int): Number of surfaces ranked (before `limit`).
            strategy (Strategy): How to rank the surfaces for an item.
            surfaces (list[RankedSurface]): The best surfaces first: `surfaces[0]` is the suggestion, the rest are the
                alternatives with their `p`. Every surface of the environment unless a `limit` was
                given ([`SearchOptions::limit`]). Ties: higher score, then more recent sighting,
                then surface name.
            not_seen_since (int | None | Unset):
            seed (int | None | Unset): Seed used (random strategies only).
            suggestion (None | str | Unset): The argmax (`null` if the environment has no surfaces).
     """

    at: int
    item: str
    ranked: int
    strategy: Strategy
    surfaces: list[RankedSurface]
    not_seen_since: int | None | Unset = UNSET
    seed: int | None | Unset = UNSET
    suggestion: None | str | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.ranked_surface import RankedSurface # noqa: PLC0415
        at = self.at

        item = self.item

        ranked = self.ranked

        strategy = self.strategy.value

        surfaces = []
        for surfaces_item_data in self.surfaces:
            surfaces_item = surfaces_item_data.to_dict()
            surfaces.append(surfaces_item)



        not_seen_since: int | None | Unset
        if isinstance(self.not_seen_since, Unset):
            not_seen_since = UNSET
        else:
            not_seen_since = self.not_seen_since

        seed: int | None | Unset
        if isinstance(self.seed, Unset):
            seed = UNSET
        else:
            seed = self.seed

        suggestion: None | str | Unset
        if isinstance(self.suggestion, Unset):
            suggestion = UNSET
        else:
            suggestion = self.suggestion


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "at": at,
            "item": item,
            "ranked": ranked,
            "strategy": strategy,
            "surfaces": surfaces,
        })
        if not_seen_since is not UNSET:
            field_dict["not_seen_since"] = not_seen_since
        if seed is not UNSET:
            field_dict["seed"] = seed
        if suggestion is not UNSET:
            field_dict["suggestion"] = suggestion

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.ranked_surface import RankedSurface # noqa: PLC0415
        d = dict(src_dict)
        at = d.pop("at")

        item = d.pop("item")

        ranked = d.pop("ranked")

        strategy = Strategy(d.pop("strategy"))




        surfaces = []
        _surfaces = d.pop("surfaces")
        for surfaces_item_data in (_surfaces):
            surfaces_item = RankedSurface.from_dict(surfaces_item_data)



            surfaces.append(surfaces_item)


        def _parse_not_seen_since(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        not_seen_since = _parse_not_seen_since(d.pop("not_seen_since", UNSET))


        def _parse_seed(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        seed = _parse_seed(d.pop("seed", UNSET))


        def _parse_suggestion(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        suggestion = _parse_suggestion(d.pop("suggestion", UNSET))


        suggestion = cls(
            at=at,
            item=item,
            ranked=ranked,
            strategy=strategy,
            surfaces=surfaces,
            not_seen_since=not_seen_since,
            seed=seed,
            suggestion=suggestion,
        )


        suggestion.additional_properties = d
        return suggestion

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
