from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast

if TYPE_CHECKING:
  from ..models.plan import Plan





T = TypeVar("T", bound="Plans")



@_attrs_define
class Plans:
    """ Greedy and optimal plans of a template with default options.

        Attributes:
            error (None | str | Unset):
            greedy (None | Plan | Unset):
            optimal (None | Plan | Unset):
     """

    error: None | str | Unset = UNSET
    greedy: None | Plan | Unset = UNSET
    optimal: None | Plan | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.plan import Plan # noqa: PLC0415
        error: None | str | Unset
        if isinstance(self.error, Unset):
            error = UNSET
        else:
            error = self.error

        greedy: dict[str, Any] | None | Unset
        if isinstance(self.greedy, Unset):
            greedy = UNSET
        elif isinstance(self.greedy, Plan):
            greedy = self.greedy.to_dict()
        else:
            greedy = self.greedy

        optimal: dict[str, Any] | None | Unset
        if isinstance(self.optimal, Unset):
            optimal = UNSET
        elif isinstance(self.optimal, Plan):
            optimal = self.optimal.to_dict()
        else:
            optimal = self.optimal


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
        })
        if error is not UNSET:
            field_dict["error"] = error
        if greedy is not UNSET:
            field_dict["greedy"] = greedy
        if optimal is not UNSET:
            field_dict["optimal"] = optimal

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.plan import Plan # noqa: PLC0415
        d = dict(src_dict)
        def _parse_error(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        error = _parse_error(d.pop("error", UNSET))


        def _parse_greedy(data: object) -> None | Plan | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                greedy_type_0 = Plan.from_dict(data)



                return greedy_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(None | Plan | Unset, data)

        greedy = _parse_greedy(d.pop("greedy", UNSET))


        def _parse_optimal(data: object) -> None | Plan | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                optimal_type_0 = Plan.from_dict(data)



                return optimal_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(None | Plan | Unset, data)

        optimal = _parse_optimal(d.pop("optimal", UNSET))


        plans = cls(
            error=error,
            greedy=greedy,
            optimal=optimal,
        )


        plans.additional_properties = d
        return plans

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
