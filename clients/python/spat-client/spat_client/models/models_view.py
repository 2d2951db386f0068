from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast

if TYPE_CHECKING:
  from ..models.gap_stats import GapStats
  from ..models.pair_state import PairState
  from ..models.surface_clock import SurfaceClock





T = TypeVar("T", bound="ModelsView")



@_attrs_define
class ModelsView:
    """ The persistence models of an environment.

        Attributes:
            clocks (list[SurfaceClock]): One clock per active surface, in the environment's order.
            environment_id (int):
            gaps (GapStats): Environment-level gap statistics for TP Random: the smallest and largest positive gap
                between consecutive applied snapshots (any surface), in arrival order.
            limit (int):
            offset (int):
            pairs (list[PairState]): One page of the (item, surface) models that match, by item then surface (pairs of
                retired items and surfaces included: their history is kept).
            seed (int): Seed of the removal-time draws.
            total (int): How many pairs match.
     """

    clocks: list[SurfaceClock]
    environment_id: int
    gaps: GapStats
    limit: int
    offset: int
    pairs: list[PairState]
    seed: int
    total: int
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.gap_stats import GapStats # noqa: PLC0415
        from ..models.pair_state import PairState # noqa: PLC0415
        from ..models.surface_clock import SurfaceClock # noqa: PLC0415
        clocks = []
        for clocks_item_data in self.clocks:
            clocks_item = clocks_item_data.to_dict()
            clocks.append(clocks_item)



        environment_id = self.environment_id

        gaps = self.gaps.to_dict()

        limit = self.limit

        offset = self.offset

        pairs = []
        for pairs_item_data in self.pairs:
            pairs_item = pairs_item_data.to_dict()
            pairs.append(pairs_item)



        seed = self.seed

        total = self.total


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "clocks": clocks,
            "environment_id": environment_id,
            "gaps": gaps,
            "limit": limit,
            "offset": offset,
            "pairs": pairs,
            "seed": seed,
            "total": total,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.gap_stats import GapStats # noqa: PLC0415
        from ..models.pair_state import PairState # noqa: PLC0415
        from ..models.surface_clock import SurfaceClock # noqa: PLC0415
        d = dict(src_dict)
        clocks = []
        _clocks = d.pop("clocks")
        for clocks_item_data in (_clocks):
            clocks_item = SurfaceClock.from_dict(clocks_item_data)



            clocks.append(clocks_item)


        environment_id = d.pop("environment_id")

        gaps = GapStats.from_dict(d.pop("gaps"))




        limit = d.pop("limit")

        offset = d.pop("offset")

        pairs = []
        _pairs = d.pop("pairs")
        for pairs_item_data in (_pairs):
            pairs_item = PairState.from_dict(pairs_item_data)



            pairs.append(pairs_item)


        seed = d.pop("seed")

        total = d.pop("total")

        models_view = cls(
            clocks=clocks,
            environment_id=environment_id,
            gaps=gaps,
            limit=limit,
            offset=offset,
            pairs=pairs,
            seed=seed,
            total=total,
        )


        models_view.additional_properties = d
        return models_view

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
