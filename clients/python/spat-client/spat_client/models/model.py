from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast

if TYPE_CHECKING:
  from ..models.pose import Pose
  from ..models.reference import Reference





T = TypeVar("T", bound="Model")



@_attrs_define
class Model:
    """ One placement model λ: item i relative to reference o, from the GMM of D(i | o).

        Attributes:
            cluster (int): Component index of the chosen cluster, and its number of points.
            cluster_size (int):
            converged (bool):
            covariance (list[list[float]]): Covariance of (x, y, θ) of the chosen cluster.
            item (str):
            iterations (int):
            k (int): Gaussian components, as chosen by the K method of the parameters.
            key (str): Dataset key `item|kind:name`.
            log_likelihood (float): Total log-likelihood of the dataset under the final mixture.
            mean (Pose): A planar pose: position in metres and heading in radians, relative to a parent frame.
            n (int): Points of the dataset.
            phi (float): α·π/δ + (1 − α)·ψ.
            pi (float): Eq. 5.2 (smaller is better).
            psi (float): Likelihood-weighted share of points placed before the reference (thesis Eq. 6.3 as `docs/thesis-
                map.md` reads it).
            reference (Reference): A reference frame: a surface by name, a POI by type, or an item by type.
            valid (bool): π ≤ δ.
     """

    cluster: int
    cluster_size: int
    converged: bool
    covariance: list[list[float]]
    item: str
    iterations: int
    k: int
    key: str
    log_likelihood: float
    mean: Pose
    n: int
    phi: float
    pi: float
    psi: float
    reference: Reference
    valid: bool
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.pose import Pose # noqa: PLC0415
        from ..models.reference import Reference # noqa: PLC0415
        cluster = self.cluster

        cluster_size = self.cluster_size

        converged = self.converged

        covariance = []
        for covariance_item_data in self.covariance:
            covariance_item = covariance_item_data


            covariance.append(covariance_item)



        item = self.item

        iterations = self.iterations

        k = self.k

        key = self.key

        log_likelihood = self.log_likelihood

        mean = self.mean.to_dict()

        n = self.n

        phi = self.phi

        pi = self.pi

        psi = self.psi

        reference = self.reference.to_dict()

        valid = self.valid


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "cluster": cluster,
            "cluster_size": cluster_size,
            "converged": converged,
            "covariance": covariance,
            "item": item,
            "iterations": iterations,
            "k": k,
            "key": key,
            "log_likelihood": log_likelihood,
            "mean": mean,
            "n": n,
            "phi": phi,
            "pi": pi,
            "psi": psi,
            "reference": reference,
            "valid": valid,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.pose import Pose # noqa: PLC0415
        from ..models.reference import Reference # noqa: PLC0415
        d = dict(src_dict)
        cluster = d.pop("cluster")

        cluster_size = d.pop("cluster_size")

        converged = d.pop("converged")

        covariance = []
        _covariance = d.pop("covariance")
        for covariance_item_data in (_covariance):
            covariance_item = cast(list[float], covariance_item_data)

            covariance.append(covariance_item)


        item = d.pop("item")

        iterations = d.pop("iterations")

        k = d.pop("k")

        key = d.pop("key")

        log_likelihood = d.pop("log_likelihood")

        mean = Pose.from_dict(d.pop("mean"))




        n = d.pop("n")

        phi = d.pop("phi")

        pi = d.pop("pi")

        psi = d.pop("psi")

        reference = Reference.from_dict(d.pop("reference"))




        valid = d.pop("valid")

        model = cls(
            cluster=cluster,
            cluster_size=cluster_size,
            converged=converged,
            covariance=covariance,
            item=item,
            iterations=iterations,
            k=k,
            key=key,
            log_likelihood=log_likelihood,
            mean=mean,
            n=n,
            phi=phi,
            pi=pi,
            psi=psi,
            reference=reference,
            valid=valid,
        )


        model.additional_properties = d
        return model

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
