from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast

if TYPE_CHECKING:
  from ..models.learn_params import LearnParams





T = TypeVar("T", bound="TaskPatch")



@_attrs_define
class TaskPatch:
    """ A change of a task's learning settings (admin): any of the two members.

        Attributes:
            params (LearnParams | None | Unset):
            public (bool | None | Unset): Marks the task's template, plans and placement answers public (or private again).
     """

    params: LearnParams | None | Unset = UNSET
    public: bool | None | Unset = UNSET





    def to_dict(self) -> dict[str, Any]:
        from ..models.learn_params import LearnParams # noqa: PLC0415
        params: dict[str, Any] | None | Unset
        if isinstance(self.params, Unset):
            params = UNSET
        elif isinstance(self.params, LearnParams):
            params = self.params.to_dict()
        else:
            params = self.params

        public: bool | None | Unset
        if isinstance(self.public, Unset):
            public = UNSET
        else:
            public = self.public


        field_dict: dict[str, Any] = {}

        field_dict.update({
        })
        if params is not UNSET:
            field_dict["params"] = params
        if public is not UNSET:
            field_dict["public"] = public

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.learn_params import LearnParams # noqa: PLC0415
        d = dict(src_dict)
        def _parse_params(data: object) -> LearnParams | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                params_type_0 = LearnParams.from_dict(data)



                return params_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(LearnParams | None | Unset, data)

        params = _parse_params(d.pop("params", UNSET))


        def _parse_public(data: object) -> bool | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(bool | None | Unset, data)

        public = _parse_public(d.pop("public", UNSET))


        task_patch = cls(
            params=params,
            public=public,
        )

        return task_patch

