from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..models.k_method import KMethod
from ..types import UNSET, Unset






T = TypeVar("T", bound="LearnParams")



@_attrs_define
class LearnParams:
    """ Parameters of dataset generation (Alg. 2), EM (§2.4), the choice of K (Alg. 1 or a
    noise-aware method), ranking (Eq. 5.2, 6.1) and validity (π ≤ δ). Every field has a
    default; JSON may give any subset.

        Attributes:
            alpha (float | Unset): Weight α of π/δ against ψ in Φ (Eq. 6.1), in [0, 1]. Default: 0.5.
            delta (float | Unset): Validity threshold δ: a model is valid when π ≤ δ; > 0. Default: 1.1.
            delta_prune (float | Unset): δ_prune of Alg. 2 line 18: keep a dataset only with ≥ δ_prune·|D| points, in [0,
                1]. Default: 0.05.
            em_inits (int | Unset): k-means++ starts per EM fit of the non-thesis K methods (the best likelihood wins),
                1 ..= 10. Default: 3.
            folds (int | Unset): Folds n of the cross-validating K methods (leave-one-out below this many points),
                2 ..= 100. Default: 10.
            k_max (int | Unset): Upper bound on K, 1 ..= 50. Default: 10.
            k_method (KMethod | Unset): How K is chosen for a dataset.
            max_iter (int | Unset): EM iteration limit, 1 ..= 10 000. Default: 100.
            reg_covar (float | Unset): Ridge added to every covariance diagonal, ≥ 0. Default: 1e-06.
            seed (int | Unset): Task seed; each dataset's seed derives from it and the dataset's size (not its
                name, so equivalent datasets get equal fits). At most 2^63 − 1, so every client's
                signed 64-bit integers hold it. Default: 0.
            tol (float | Unset): EM stops when the mean per-point log-likelihood changes by less than this, ≥ 0. Default:
                0.001.
     """

    alpha: float | Unset = 0.5
    delta: float | Unset = 1.1
    delta_prune: float | Unset = 0.05
    em_inits: int | Unset = 3
    folds: int | Unset = 10
    k_max: int | Unset = 10
    k_method: KMethod | Unset = UNSET
    max_iter: int | Unset = 100
    reg_covar: float | Unset = 1e-06
    seed: int | Unset = 0
    tol: float | Unset = 0.001
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        alpha = self.alpha

        delta = self.delta

        delta_prune = self.delta_prune

        em_inits = self.em_inits

        folds = self.folds

        k_max = self.k_max

        k_method: str | Unset = UNSET
        if not isinstance(self.k_method, Unset):
            k_method = self.k_method.value


        max_iter = self.max_iter

        reg_covar = self.reg_covar

        seed = self.seed

        tol = self.tol


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
        })
        if alpha is not UNSET:
            field_dict["alpha"] = alpha
        if delta is not UNSET:
            field_dict["delta"] = delta
        if delta_prune is not UNSET:
            field_dict["delta_prune"] = delta_prune
        if em_inits is not UNSET:
            field_dict["em_inits"] = em_inits
        if folds is not UNSET:
            field_dict["folds"] = folds
        if k_max is not UNSET:
            field_dict["k_max"] = k_max
        if k_method is not UNSET:
            field_dict["k_method"] = k_method
        if max_iter is not UNSET:
            field_dict["max_iter"] = max_iter
        if reg_covar is not UNSET:
            field_dict["reg_covar"] = reg_covar
        if seed is not UNSET:
            field_dict["seed"] = seed
        if tol is not UNSET:
            field_dict["tol"] = tol

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        alpha = d.pop("alpha", UNSET)

        delta = d.pop("delta", UNSET)

        delta_prune = d.pop("delta_prune", UNSET)

        em_inits = d.pop("em_inits", UNSET)

        folds = d.pop("folds", UNSET)

        k_max = d.pop("k_max", UNSET)

        _k_method = d.pop("k_method", UNSET)
        k_method: KMethod | Unset
        if isinstance(_k_method,  Unset):
            k_method = UNSET
        else:
            k_method = KMethod(_k_method)




        max_iter = d.pop("max_iter", UNSET)

        reg_covar = d.pop("reg_covar", UNSET)

        seed = d.pop("seed", UNSET)

        tol = d.pop("tol", UNSET)

        learn_params = cls(
            alpha=alpha,
            delta=delta,
            delta_prune=delta_prune,
            em_inits=em_inits,
            folds=folds,
            k_max=k_max,
            k_method=k_method,
            max_iter=max_iter,
            reg_covar=reg_covar,
            seed=seed,
            tol=tol,
        )


        learn_params.additional_properties = d
        return learn_params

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
