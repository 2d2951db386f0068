from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast

if TYPE_CHECKING:
  from ..models.layout import Layout
  from ..models.world_input_items import WorldInputItems





T = TypeVar("T", bound="WorldInput")



@_attrs_define
class WorldInput:
    """ The world a robot asks about: a stored configuration, or its own layout, plus the
    world-frame poses of items already placed.

        Attributes:
            configuration_id (int | None | Unset): A configuration of the task's world.
            items (WorldInputItems | Unset): World-frame poses of items present, by item type.
            layout (Layout | None | Unset):
     """

    configuration_id: int | None | Unset = UNSET
    items: WorldInputItems | Unset = UNSET
    layout: Layout | None | Unset = UNSET





    def to_dict(self) -> dict[str, Any]:
        from ..models.layout import Layout # noqa: PLC0415
        from ..models.world_input_items import WorldInputItems # noqa: PLC0415
        configuration_id: int | None | Unset
        if isinstance(self.configuration_id, Unset):
            configuration_id = UNSET
        else:
            configuration_id = self.configuration_id

        items: dict[str, Any] | Unset = UNSET
        if not isinstance(self.items, Unset):
            items = self.items.to_dict()

        layout: dict[str, Any] | None | Unset
        if isinstance(self.layout, Unset):
            layout = UNSET
        elif isinstance(self.layout, Layout):
            layout = self.layout.to_dict()
        else:
            layout = self.layout


        field_dict: dict[str, Any] = {}

        field_dict.update({
        })
        if configuration_id is not UNSET:
            field_dict["configuration_id"] = configuration_id
        if items is not UNSET:
            field_dict["items"] = items
        if layout is not UNSET:
            field_dict["layout"] = layout

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.layout import Layout # noqa: PLC0415
        from ..models.world_input_items import WorldInputItems # noqa: PLC0415
        d = dict(src_dict)
        def _parse_configuration_id(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        configuration_id = _parse_configuration_id(d.pop("configuration_id", UNSET))


        _items = d.pop("items", UNSET)
        items: WorldInputItems | Unset
        if isinstance(_items,  Unset):
            items = UNSET
        else:
            items = WorldInputItems.from_dict(_items)




        def _parse_layout(data: object) -> Layout | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                layout_type_0 = Layout.from_dict(data)



                return layout_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(Layout | None | Unset, data)

        layout = _parse_layout(d.pop("layout", UNSET))


        world_input = cls(
            configuration_id=configuration_id,
            items=items,
            layout=layout,
        )

        return world_input

