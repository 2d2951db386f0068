from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast

if TYPE_CHECKING:
  from ..models.placement_input import PlacementInput
  from ..models.thesis_placement import ThesisPlacement





T = TypeVar("T", bound="ImportSessionInput")



@_attrs_define
class ImportSessionInput:
    """ One demonstration to import: a configuration of the task's world and its placements.

        Attributes:
            configuration_id (int):
            placements (list[PlacementInput | ThesisPlacement]): In order: today's shape (`item`, `surface`, `pose`, `seq`),
                or the thesis's
                (`{"surface": {"name"}, "item": {"name", "position": {x, y, theta}}}`, whose `seq` is
                its place in the list unless given).
            external_id (None | str | Unset): The researcher's own id for the demonstration; unique per task.
     """

    configuration_id: int
    placements: list[PlacementInput | ThesisPlacement]
    external_id: None | str | Unset = UNSET





    def to_dict(self) -> dict[str, Any]:
        from ..models.placement_input import PlacementInput # noqa: PLC0415
        from ..models.thesis_placement import ThesisPlacement # noqa: PLC0415
        configuration_id = self.configuration_id

        placements = []
        for placements_item_data in self.placements:
            placements_item: dict[str, Any]
            if isinstance(placements_item_data, PlacementInput):
                placements_item = placements_item_data.to_dict()
            else:
                placements_item = placements_item_data.to_dict()

            placements.append(placements_item)



        external_id: None | str | Unset
        if isinstance(self.external_id, Unset):
            external_id = UNSET
        else:
            external_id = self.external_id


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "configuration_id": configuration_id,
            "placements": placements,
        })
        if external_id is not UNSET:
            field_dict["external_id"] = external_id

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.placement_input import PlacementInput # noqa: PLC0415
        from ..models.thesis_placement import ThesisPlacement # noqa: PLC0415
        d = dict(src_dict)
        configuration_id = d.pop("configuration_id")

        placements = []
        _placements = d.pop("placements")
        for placements_item_data in (_placements):
            def _parse_placements_item(data: object) -> PlacementInput | ThesisPlacement:
                try:
                    if not isinstance(data, dict):
                        raise TypeError()
                    componentsschemas_import_placement_type_0 = PlacementInput.from_dict(data)



                    return componentsschemas_import_placement_type_0
                except (TypeError, ValueError, AttributeError, KeyError):
                    pass
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_import_placement_type_1 = ThesisPlacement.from_dict(data)



                return componentsschemas_import_placement_type_1

            placements_item = _parse_placements_item(placements_item_data)

            placements.append(placements_item)


        def _parse_external_id(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        external_id = _parse_external_id(d.pop("external_id", UNSET))


        import_session_input = cls(
            configuration_id=configuration_id,
            placements=placements,
            external_id=external_id,
        )

        return import_session_input

