from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast

if TYPE_CHECKING:
  from ..models.pair_state import PairState
  from ..models.removal import Removal
  from ..models.snapshot_record import SnapshotRecord





T = TypeVar("T", bound="MoveResult")



@_attrs_define
class MoveResult:
    """ What a robot move did.

        Attributes:
            applied (bool): False when the move was older than the newest observation or move of `from` or
                `to`: stored and flagged `out_of_order`, models unchanged.
            pairs (list[PairState]): The states of (item, from) and (item, to) now stored.
            snapshot (SnapshotRecord): A stored observation snapshot.
            removal (None | Removal | Unset):
     """

    applied: bool
    pairs: list[PairState]
    snapshot: SnapshotRecord
    removal: None | Removal | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.pair_state import PairState # noqa: PLC0415
        from ..models.removal import Removal # noqa: PLC0415
        from ..models.snapshot_record import SnapshotRecord # noqa: PLC0415
        applied = self.applied

        pairs = []
        for pairs_item_data in self.pairs:
            pairs_item = pairs_item_data.to_dict()
            pairs.append(pairs_item)



        snapshot = self.snapshot.to_dict()

        removal: dict[str, Any] | None | Unset
        if isinstance(self.removal, Unset):
            removal = UNSET
        elif isinstance(self.removal, Removal):
            removal = self.removal.to_dict()
        else:
            removal = self.removal


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "applied": applied,
            "pairs": pairs,
            "snapshot": snapshot,
        })
        if removal is not UNSET:
            field_dict["removal"] = removal

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.pair_state import PairState # noqa: PLC0415
        from ..models.removal import Removal # noqa: PLC0415
        from ..models.snapshot_record import SnapshotRecord # noqa: PLC0415
        d = dict(src_dict)
        applied = d.pop("applied")

        pairs = []
        _pairs = d.pop("pairs")
        for pairs_item_data in (_pairs):
            pairs_item = PairState.from_dict(pairs_item_data)



            pairs.append(pairs_item)


        snapshot = SnapshotRecord.from_dict(d.pop("snapshot"))




        def _parse_removal(data: object) -> None | Removal | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                removal_type_0 = Removal.from_dict(data)



                return removal_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(None | Removal | Unset, data)

        removal = _parse_removal(d.pop("removal", UNSET))


        move_result = cls(
            applied=applied,
            pairs=pairs,
            snapshot=snapshot,
            removal=removal,
        )


        move_result.additional_properties = d
        return move_result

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
