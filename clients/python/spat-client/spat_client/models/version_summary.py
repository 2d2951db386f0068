from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast

if TYPE_CHECKING:
  from ..models.learn_params import LearnParams





T = TypeVar("T", bound="VersionSummary")



@_attrs_define
class VersionSummary:
    """ One stored version.

        Attributes:
            code_version (str): The code that trained it.
            etag (str): The content hash of the stored template: equal data and parameters give an equal
                tag.
            params (LearnParams): Parameters of dataset generation (Alg. 2), EM (§2.4), the choice of K (Alg. 1 or a
                noise-aware method), ranking (Eq. 5.2, 6.1) and validity (π ≤ δ). Every field has a
                default; JSON may give any subset.
            placements (int):
            trained_at (int): Epoch milliseconds (UTC).
            version (int):
            watermark (int):
     """

    code_version: str
    etag: str
    params: LearnParams
    placements: int
    trained_at: int
    version: int
    watermark: int
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.learn_params import LearnParams # noqa: PLC0415
        code_version = self.code_version

        etag = self.etag

        params = self.params.to_dict()

        placements = self.placements

        trained_at = self.trained_at

        version = self.version

        watermark = self.watermark


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "code_version": code_version,
            "etag": etag,
            "params": params,
            "placements": placements,
            "trained_at": trained_at,
            "version": version,
            "watermark": watermark,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.learn_params import LearnParams # noqa: PLC0415
        d = dict(src_dict)
        code_version = d.pop("code_version")

        etag = d.pop("etag")

        params = LearnParams.from_dict(d.pop("params"))




        placements = d.pop("placements")

        trained_at = d.pop("trained_at")

        version = d.pop("version")

        watermark = d.pop("watermark")

        version_summary = cls(
            code_version=code_version,
            etag=etag,
            params=params,
            placements=placements,
            trained_at=trained_at,
            version=version,
            watermark=watermark,
        )


        version_summary.additional_properties = d
        return version_summary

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
