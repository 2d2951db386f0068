from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast

if TYPE_CHECKING:
  from ..models.hypothesis_brief import HypothesisBrief





T = TypeVar("T", bound="HypothesisChange")



@_attrs_define
class HypothesisChange:
    """ A hypothesis in both versions whose rank, π, Φ, K or validity changed.

        Attributes:
            from_ (HypothesisBrief): One hypothesis, briefly.
            key (str):
            phi_delta (float): Φ(to) − Φ(from).
            pi_delta (float): π(to) − π(from).
            rank_changed (bool):
            to (HypothesisBrief): One hypothesis, briefly.
     """

    from_: HypothesisBrief
    key: str
    phi_delta: float
    pi_delta: float
    rank_changed: bool
    to: HypothesisBrief
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.hypothesis_brief import HypothesisBrief # noqa: PLC0415
        from_ = self.from_.to_dict()

        key = self.key

        phi_delta = self.phi_delta

        pi_delta = self.pi_delta

        rank_changed = self.rank_changed

        to = self.to.to_dict()


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "from": from_,
            "key": key,
            "phi_delta": phi_delta,
            "pi_delta": pi_delta,
            "rank_changed": rank_changed,
            "to": to,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.hypothesis_brief import HypothesisBrief # noqa: PLC0415
        d = dict(src_dict)
        from_ = HypothesisBrief.from_dict(d.pop("from"))




        key = d.pop("key")

        phi_delta = d.pop("phi_delta")

        pi_delta = d.pop("pi_delta")

        rank_changed = d.pop("rank_changed")

        to = HypothesisBrief.from_dict(d.pop("to"))




        hypothesis_change = cls(
            from_=from_,
            key=key,
            phi_delta=phi_delta,
            pi_delta=pi_delta,
            rank_changed=rank_changed,
            to=to,
        )


        hypothesis_change.additional_properties = d
        return hypothesis_change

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
