from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast






T = TypeVar("T", bound="KScore")



@_attrs_define
class KScore:
    """ The score of one K: held-out log-likelihood (cross-validating methods) or BIC.

        Attributes:
            k (int):
            bic (float | None | Unset): BIC of the fit on all points (BIC methods only; smaller is better).
            heldout_log_likelihood (float | None | Unset): Summed held-out log-likelihood over all folds (`null` when a fold
                failed or the
                method does not cross-validate).
     """

    k: int
    bic: float | None | Unset = UNSET
    heldout_log_likelihood: float | None | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        k = self.k

        bic: float | None | Unset
        if isinstance(self.bic, Unset):
            bic = UNSET
        else:
            bic = self.bic

        heldout_log_likelihood: float | None | Unset
        if isinstance(self.heldout_log_likelihood, Unset):
            heldout_log_likelihood = UNSET
        else:
            heldout_log_likelihood = self.heldout_log_likelihood


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "k": k,
        })
        if bic is not UNSET:
            field_dict["bic"] = bic
        if heldout_log_likelihood is not UNSET:
            field_dict["heldout_log_likelihood"] = heldout_log_likelihood

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        k = d.pop("k")

        def _parse_bic(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        bic = _parse_bic(d.pop("bic", UNSET))


        def _parse_heldout_log_likelihood(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        heldout_log_likelihood = _parse_heldout_log_likelihood(d.pop("heldout_log_likelihood", UNSET))


        k_score = cls(
            k=k,
            bic=bic,
            heldout_log_likelihood=heldout_log_likelihood,
        )


        k_score.additional_properties = d
        return k_score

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
