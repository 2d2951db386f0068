from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast






T = TypeVar("T", bound="RankedSurface")



@_attrs_define
class RankedSurface:
    """ One surface in a ranking.

        Attributes:
            observations (int):
            present (bool): Marked present at the latest observation of the surface.
            probability (float): Eq. 7.3 with the learned μ (0 if the item was never seen there in learning mode).
            rank (int): 1 = the suggestion.
            score (float): What the strategy ranked by (higher first): P for tpm/tp_random/context, the last
                sighting time for last_seen, the observation count for most_frequent, 1/|S| for
                random.
            surface (str):
            last_seen (int | None | Unset):
            mu (float | None | Unset): Learned μ in ms; `null` when never seen there *or* never seen to leave (μ = ∞;
                then `last_seen` is set and `probability` is 1).
            p (float | None | Unset): The strategy's own probability that the item is here: Eq. 7.3 for tpm/tp_random
                (independent per surface), a distribution over the surfaces for routine/context,
                1/|S| for random; `null` for last_seen and most_frequent (no probability).
     """

    observations: int
    present: bool
    probability: float
    rank: int
    score: float
    surface: str
    last_seen: int | None | Unset = UNSET
    mu: float | None | Unset = UNSET
    p: float | None | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        observations = self.observations

        present = self.present

        probability = self.probability

        rank = self.rank

        score = self.score

        surface = self.surface

        last_seen: int | None | Unset
        if isinstance(self.last_seen, Unset):
            last_seen = UNSET
        else:
            last_seen = self.last_seen

        mu: float | None | Unset
        if isinstance(self.mu, Unset):
            mu = UNSET
        else:
            mu = self.mu

        p: float | None | Unset
        if isinstance(self.p, Unset):
            p = UNSET
        else:
            p = self.p


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "observations": observations,
            "present": present,
            "probability": probability,
            "rank": rank,
            "score": score,
            "surface": surface,
        })
        if last_seen is not UNSET:
            field_dict["last_seen"] = last_seen
        if mu is not UNSET:
            field_dict["mu"] = mu
        if p is not UNSET:
            field_dict["p"] = p

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        observations = d.pop("observations")

        present = d.pop("present")

        probability = d.pop("probability")

        rank = d.pop("rank")

        score = d.pop("score")

        surface = d.pop("surface")

        def _parse_last_seen(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        last_seen = _parse_last_seen(d.pop("last_seen", UNSET))


        def _parse_mu(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        mu = _parse_mu(d.pop("mu", UNSET))


        def _parse_p(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        p = _parse_p(d.pop("p", UNSET))


        ranked_surface = cls(
            observations=observations,
            present=present,
            probability=probability,
            rank=rank,
            score=score,
            surface=surface,
            last_seen=last_seen,
            mu=mu,
            p=p,
        )


        ranked_surface.additional_properties = d
        return ranked_surface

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
