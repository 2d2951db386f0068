from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..models.plan_strategy import PlanStrategy
from ..types import UNSET, Unset
from typing import cast

if TYPE_CHECKING:
  from ..models.layout import Layout
  from ..models.plan_request_items import PlanRequestItems





T = TypeVar("T", bound="PlanRequest")



@_attrs_define
class PlanRequest:
    """ A plan grounded in the robot's own world.

        Attributes:
            alpha (float | None | Unset):
            configuration_id (int | None | Unset): A configuration of the task's world.
            delta (float | None | Unset):
            items (PlanRequestItems | Unset): World-frame poses of items present, by item type.
            layout (Layout | None | Unset):
            strategy (PlanStrategy | Unset): Which planner orders the steps.
            version (int | None | Unset):
     """

    alpha: float | None | Unset = UNSET
    configuration_id: int | None | Unset = UNSET
    delta: float | None | Unset = UNSET
    items: PlanRequestItems | Unset = UNSET
    layout: Layout | None | Unset = UNSET
    strategy: PlanStrategy | Unset = UNSET
    version: int | None | Unset = UNSET





    def to_dict(self) -> dict[str, Any]:
        from ..models.layout import Layout # noqa: PLC0415
        from ..models.plan_request_items import PlanRequestItems # noqa: PLC0415
        alpha: float | None | Unset
        if isinstance(self.alpha, Unset):
            alpha = UNSET
        else:
            alpha = self.alpha

        configuration_id: int | None | Unset
        if isinstance(self.configuration_id, Unset):
            configuration_id = UNSET
        else:
            configuration_id = self.configuration_id

        delta: float | None | Unset
        if isinstance(self.delta, Unset):
            delta = UNSET
        else:
            delta = self.delta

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

        strategy: str | Unset = UNSET
        if not isinstance(self.strategy, Unset):
            strategy = self.strategy.value


        version: int | None | Unset
        if isinstance(self.version, Unset):
            version = UNSET
        else:
            version = self.version


        field_dict: dict[str, Any] = {}

        field_dict.update({
        })
        if alpha is not UNSET:
            field_dict["alpha"] = alpha
        if configuration_id is not UNSET:
            field_dict["configuration_id"] = configuration_id
        if delta is not UNSET:
            field_dict["delta"] = delta
        if items is not UNSET:
            field_dict["items"] = items
        if layout is not UNSET:
            field_dict["layout"] = layout
        if strategy is not UNSET:
            field_dict["strategy"] = strategy
        if version is not UNSET:
            field_dict["version"] = version

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.layout import Layout # noqa: PLC0415
        from ..models.plan_request_items import PlanRequestItems # noqa: PLC0415
        d = dict(src_dict)
        def _parse_alpha(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        alpha = _parse_alpha(d.pop("alpha", UNSET))


        def _parse_configuration_id(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        configuration_id = _parse_configuration_id(d.pop("configuration_id", UNSET))


        def _parse_delta(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        delta = _parse_delta(d.pop("delta", UNSET))


        _items = d.pop("items", UNSET)
        items: PlanRequestItems | Unset
        if isinstance(_items,  Unset):
            items = UNSET
        else:
            items = PlanRequestItems.from_dict(_items)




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


        _strategy = d.pop("strategy", UNSET)
        strategy: PlanStrategy | Unset
        if isinstance(_strategy,  Unset):
            strategy = UNSET
        else:
            strategy = PlanStrategy(_strategy)




        def _parse_version(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        version = _parse_version(d.pop("version", UNSET))


        plan_request = cls(
            alpha=alpha,
            configuration_id=configuration_id,
            delta=delta,
            items=items,
            layout=layout,
            strategy=strategy,
            version=version,
        )

        return plan_request

