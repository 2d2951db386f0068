from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..models.k_method import KMethod
from ..types import UNSET, Unset
from typing import cast

if TYPE_CHECKING:
  from ..models.k_score import KScore





T = TypeVar("T", bound="KSelection")



@_attrs_define
class KSelection:
    """ The K chosen for a dataset, by which method, and the scores that chose it.

        Attributes:
            cap (int): Largest K that could be tried (`k_max`, the smallest training fold).
            folds (int): Folds used (n, or the number of points for leave-one-out; 0 without CV).
            k (int):
            scores (list[KScore]):
            method (KMethod | Unset): How K is chosen for a dataset.
     """

    cap: int
    folds: int
    k: int
    scores: list[KScore]
    method: KMethod | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.k_score import KScore # noqa: PLC0415
        cap = self.cap

        folds = self.folds

        k = self.k

        scores = []
        for scores_item_data in self.scores:
            scores_item = scores_item_data.to_dict()
            scores.append(scores_item)



        method: str | Unset = UNSET
        if not isinstance(self.method, Unset):
            method = self.method.value



        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "cap": cap,
            "folds": folds,
            "k": k,
            "scores": scores,
        })
        if method is not UNSET:
            field_dict["method"] = method

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.k_score import KScore # noqa: PLC0415
        d = dict(src_dict)
        cap = d.pop("cap")

        folds = d.pop("folds")

        k = d.pop("k")

        scores = []
        _scores = d.pop("scores")
        for scores_item_data in (_scores):
            scores_item = KScore.from_dict(scores_item_data)



            scores.append(scores_item)


        _method = d.pop("method", UNSET)
        method: KMethod | Unset
        if isinstance(_method,  Unset):
            method = UNSET
        else:
            method = KMethod(_method)




        k_selection = cls(
            cap=cap,
            folds=folds,
            k=k,
            scores=scores,
            method=method,
        )


        k_selection.additional_properties = d
        return k_selection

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
