from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast

if TYPE_CHECKING:
  from ..models.k_selection import KSelection
  from ..models.reference import Reference





T = TypeVar("T", bound="DatasetSelection")



@_attrs_define
class DatasetSelection:
    """ How K was chosen for one dataset of a version: the method, the K, and the score of
    every K tried (`spat_core::learn::kselect`).

        Attributes:
            item (str):
            key (str): The dataset key, `item|reference`.
            n (int): Points in the dataset.
            reference (Reference): A reference frame: a surface by name, a POI by type, or an item by type.
            selection (KSelection): The K chosen for a dataset, by which method, and the scores that chose it.
     """

    item: str
    key: str
    n: int
    reference: Reference
    selection: KSelection
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.k_selection import KSelection # noqa: PLC0415
        from ..models.reference import Reference # noqa: PLC0415
        item = self.item

        key = self.key

        n = self.n

        reference = self.reference.to_dict()

        selection = self.selection.to_dict()


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "item": item,
            "key": key,
            "n": n,
            "reference": reference,
            "selection": selection,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.k_selection import KSelection # noqa: PLC0415
        from ..models.reference import Reference # noqa: PLC0415
        d = dict(src_dict)
        item = d.pop("item")

        key = d.pop("key")

        n = d.pop("n")

        reference = Reference.from_dict(d.pop("reference"))




        selection = KSelection.from_dict(d.pop("selection"))




        dataset_selection = cls(
            item=item,
            key=key,
            n=n,
            reference=reference,
            selection=selection,
        )


        dataset_selection.additional_properties = d
        return dataset_selection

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
