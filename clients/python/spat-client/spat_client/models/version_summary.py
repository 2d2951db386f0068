from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset







T = TypeVar("T", bound="VersionSummary")



@_attrs_define
class VersionSummary:
    """ One stored version.

        Attributes:
            etag (str):
            placements (int):
            trained_at (int):
            version (int):
            watermark (int):
     """

    etag: str
    placements: int
    trained_at: int
    version: int
    watermark: int
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        etag = self.etag

        placements = self.placements

        trained_at = self.trained_at

        version = self.version

        watermark = self.watermark


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "etag": etag,
            "placements": placements,
            "trained_at": trained_at,
            "version": version,
            "watermark": watermark,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        etag = d.pop("etag")

        placements = d.pop("placements")

        trained_at = d.pop("trained_at")

        version = d.pop("version")

        watermark = d.pop("watermark")

        version_summary = cls(
            etag=etag,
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
