from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast

if TYPE_CHECKING:
  from ..models.job_record_result_type_0 import JobRecordResultType0





T = TypeVar("T", bound="JobRecord")



@_attrs_define
class JobRecord:
    """ A background job (a retrain of a task's template).

        Attributes:
            attempts (int):
            created_at (int): Epoch milliseconds (UTC).
            id (int):
            kind (str): `retrain`.
            max_attempts (int):
            run_at (int): Not before this time (epoch ms).
            state (str): `pending`, `running`, `succeeded` or `failed`.
            task_id (int):
            updated_at (int): Epoch milliseconds (UTC).
            finished_at (int | None | Unset): Epoch milliseconds (UTC).
            last_error (None | str | Unset):
            locked_until (int | None | Unset): The lease of a running job.
            owner (None | str | Unset): The worker holding the lease.
            progress (None | str | Unset):
            result (JobRecordResultType0 | None | Unset): What the job produced (JSON), e.g. the template version.
     """

    attempts: int
    created_at: int
    id: int
    kind: str
    max_attempts: int
    run_at: int
    state: str
    task_id: int
    updated_at: int
    finished_at: int | None | Unset = UNSET
    last_error: None | str | Unset = UNSET
    locked_until: int | None | Unset = UNSET
    owner: None | str | Unset = UNSET
    progress: None | str | Unset = UNSET
    result: JobRecordResultType0 | None | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.job_record_result_type_0 import JobRecordResultType0 # noqa: PLC0415
        attempts = self.attempts

        created_at = self.created_at

        id = self.id

        kind = self.kind

        max_attempts = self.max_attempts

        run_at = self.run_at

        state = self.state

        task_id = self.task_id

        updated_at = self.updated_at

        finished_at: int | None | Unset
        if isinstance(self.finished_at, Unset):
            finished_at = UNSET
        else:
            finished_at = self.finished_at

        last_error: None | str | Unset
        if isinstance(self.last_error, Unset):
            last_error = UNSET
        else:
            last_error = self.last_error

        locked_until: int | None | Unset
        if isinstance(self.locked_until, Unset):
            locked_until = UNSET
        else:
            locked_until = self.locked_until

        owner: None | str | Unset
        if isinstance(self.owner, Unset):
            owner = UNSET
        else:
            owner = self.owner

        progress: None | str | Unset
        if isinstance(self.progress, Unset):
            progress = UNSET
        else:
            progress = self.progress

        result: dict[str, Any] | None | Unset
        if isinstance(self.result, Unset):
            result = UNSET
        elif isinstance(self.result, JobRecordResultType0):
            result = self.result.to_dict()
        else:
            result = self.result


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "attempts": attempts,
            "created_at": created_at,
            "id": id,
            "kind": kind,
            "max_attempts": max_attempts,
            "run_at": run_at,
            "state": state,
            "task_id": task_id,
            "updated_at": updated_at,
        })
        if finished_at is not UNSET:
            field_dict["finished_at"] = finished_at
        if last_error is not UNSET:
            field_dict["last_error"] = last_error
        if locked_until is not UNSET:
            field_dict["locked_until"] = locked_until
        if owner is not UNSET:
            field_dict["owner"] = owner
        if progress is not UNSET:
            field_dict["progress"] = progress
        if result is not UNSET:
            field_dict["result"] = result

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.job_record_result_type_0 import JobRecordResultType0 # noqa: PLC0415
        d = dict(src_dict)
        attempts = d.pop("attempts")

        created_at = d.pop("created_at")

        id = d.pop("id")

        kind = d.pop("kind")

        max_attempts = d.pop("max_attempts")

        run_at = d.pop("run_at")

        state = d.pop("state")

        task_id = d.pop("task_id")

        updated_at = d.pop("updated_at")

        def _parse_finished_at(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        finished_at = _parse_finished_at(d.pop("finished_at", UNSET))


        def _parse_last_error(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        last_error = _parse_last_error(d.pop("last_error", UNSET))


        def _parse_locked_until(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        locked_until = _parse_locked_until(d.pop("locked_until", UNSET))


        def _parse_owner(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        owner = _parse_owner(d.pop("owner", UNSET))


        def _parse_progress(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        progress = _parse_progress(d.pop("progress", UNSET))


        def _parse_result(data: object) -> JobRecordResultType0 | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                result_type_0 = JobRecordResultType0.from_dict(data)



                return result_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(JobRecordResultType0 | None | Unset, data)

        result = _parse_result(d.pop("result", UNSET))


        job_record = cls(
            attempts=attempts,
            created_at=created_at,
            id=id,
            kind=kind,
            max_attempts=max_attempts,
            run_at=run_at,
            state=state,
            task_id=task_id,
            updated_at=updated_at,
            finished_at=finished_at,
            last_error=last_error,
            locked_until=locked_until,
            owner=owner,
            progress=progress,
            result=result,
        )


        job_record.additional_properties = d
        return job_record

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
