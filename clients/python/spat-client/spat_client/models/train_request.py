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





T = TypeVar("T", bound="TrainRequest")



@_attrs_define
class TrainRequest:
    """ The optional body of `POST …/train`.

        Attributes:
            params (LearnParams | None | Unset):
     """

    params: LearnParams | None | Unset = UNSET





    def to_dict(self) -> dict[str, Any]:
        from ..models.learn_params import LearnParams # noqa: PLC0415
        params: dict[str, Any] | None | Unset
        if isinstance(self.params, Unset):
            params = UNSET
        elif isinstance(self.params, LearnParams):
            params = self.params.to_dict()
        else:
            params = self.params


        field_dict: dict[str, Any] = {}

        field_dict.update({
        })
        if params is not UNSET:
            field_dict["params"] = params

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


        train_request = cls(
            params=params,
        )

        return train_request

