from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast

if TYPE_CHECKING:
  from ..models.param_change_from import ParamChangeFrom
  from ..models.param_change_to import ParamChangeTo





T = TypeVar("T", bound="ParamChange")



@_attrs_define
class ParamChange:
    """ A parameter whose value differs.

        Attributes:
            from_ (ParamChangeFrom):
            name (str):
            to (ParamChangeTo):
     """

    from_: ParamChangeFrom
    name: str
    to: ParamChangeTo
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.param_change_from import ParamChangeFrom # noqa: PLC0415
        from ..models.param_change_to import ParamChangeTo # noqa: PLC0415
        from_ = self.from_.to_dict()

        name = self.name

        to = self.to.to_dict()


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "from": from_,
            "name": name,
            "to": to,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.param_change_from import ParamChangeFrom # noqa: PLC0415
        from ..models.param_change_to import ParamChangeTo # noqa: PLC0415
        d = dict(src_dict)
        from_ = ParamChangeFrom.from_dict(d.pop("from"))




        name = d.pop("name")

        to = ParamChangeTo.from_dict(d.pop("to"))




        param_change = cls(
            from_=from_,
            name=name,
            to=to,
        )


        param_change.additional_properties = d
        return param_change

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
