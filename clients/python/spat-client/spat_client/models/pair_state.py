from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast






T = TypeVar("T", bound="PairState")



@_attrs_define
class PairState:
    """ The persistence model of one (item, surface) pair.

        Attributes:
            first_seen (int):
            item (str):
            last_seen (int):
            mu_history (list[float]): The most recent μ estimates, oldest first (ms), at most [`MU_HISTORY_KEPT`]; the
                last one is `mu`. (Alg. 5 weighs every earlier estimate; what it needs of them is
                kept in `mu_weighted_sum_us`.)
            observations (int): Number of observations in which the item was seen on the surface.
            present (bool): Marked present (seen at the latest applied observation of the surface).
            removals (int): Number of removals (sampled or exact) folded into μ.
            surface (str):
            left_tod (list[int] | Unset): Learned removals per 15-minute time-of-day bin (UTC) of the estimated removal
                instant t_l + g (Alg. 5's draw; the exact time for a robot move), for the routine
                model's time-of-day hazard ([`super::routine`]); empty until the first removal.
            mu (float | None | Unset): Current μ in ms; `null` in JSON means ∞ (never seen to leave, P = 1).
            mu_weighted_sum_us (int | None | Unset): Σ_j j·μ̄_j over every estimate so far (j = 1 oldest; μ̄ in whole
                microseconds, as
                [`quantize_mu`] keeps them, so the sum is exact): the part of Alg. 5's weighted
                update that depends on the whole history ([`PairState::fold_removal`]), so the
                stored history can be capped and an update costs the same after any number of
                removals. Absent in state stored before the cap, whose `mu_history` is complete:
                then it is computed from that.
            tod (list[int] | Unset): Sightings per 15-minute time-of-day bin (UTC), for the context model; empty until
                the first sighting.
     """

    first_seen: int
    item: str
    last_seen: int
    mu_history: list[float]
    observations: int
    present: bool
    removals: int
    surface: str
    left_tod: list[int] | Unset = UNSET
    mu: float | None | Unset = UNSET
    mu_weighted_sum_us: int | None | Unset = UNSET
    tod: list[int] | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        first_seen = self.first_seen

        item = self.item

        last_seen = self.last_seen

        mu_history = self.mu_history



        observations = self.observations

        present = self.present

        removals = self.removals

        surface = self.surface

        left_tod: list[int] | Unset = UNSET
        if not isinstance(self.left_tod, Unset):
            left_tod = self.left_tod



        mu: float | None | Unset
        if isinstance(self.mu, Unset):
            mu = UNSET
        else:
            mu = self.mu

        mu_weighted_sum_us: int | None | Unset
        if isinstance(self.mu_weighted_sum_us, Unset):
            mu_weighted_sum_us = UNSET
        else:
            mu_weighted_sum_us = self.mu_weighted_sum_us

        tod: list[int] | Unset = UNSET
        if not isinstance(self.tod, Unset):
            tod = self.tod




        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "first_seen": first_seen,
            "item": item,
            "last_seen": last_seen,
            "mu_history": mu_history,
            "observations": observations,
            "present": present,
            "removals": removals,
            "surface": surface,
        })
        if left_tod is not UNSET:
            field_dict["left_tod"] = left_tod
        if mu is not UNSET:
            field_dict["mu"] = mu
        if mu_weighted_sum_us is not UNSET:
            field_dict["mu_weighted_sum_us"] = mu_weighted_sum_us
        if tod is not UNSET:
            field_dict["tod"] = tod

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        first_seen = d.pop("first_seen")

        item = d.pop("item")

        last_seen = d.pop("last_seen")

        mu_history = cast(list[float], d.pop("mu_history"))


        observations = d.pop("observations")

        present = d.pop("present")

        removals = d.pop("removals")

        surface = d.pop("surface")

        left_tod = cast(list[int], d.pop("left_tod", UNSET))


        def _parse_mu(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        mu = _parse_mu(d.pop("mu", UNSET))


        def _parse_mu_weighted_sum_us(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        mu_weighted_sum_us = _parse_mu_weighted_sum_us(d.pop("mu_weighted_sum_us", UNSET))


        tod = cast(list[int], d.pop("tod", UNSET))


        pair_state = cls(
            first_seen=first_seen,
            item=item,
            last_seen=last_seen,
            mu_history=mu_history,
            observations=observations,
            present=present,
            removals=removals,
            surface=surface,
            left_tod=left_tod,
            mu=mu,
            mu_weighted_sum_us=mu_weighted_sum_us,
            tod=tod,
        )


        pair_state.additional_properties = d
        return pair_state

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
