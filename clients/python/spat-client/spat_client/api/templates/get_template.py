from http import HTTPStatus
from typing import Any, cast
from urllib.parse import quote

import httpx

from ...client import AuthenticatedClient, Client
from ...types import Response, UNSET
from ... import errors

from ...models.format_ import Format
from ...models.problem import Problem
from ...models.template_view import TemplateView
from ...types import UNSET, Unset
from typing import cast



def _get_kwargs(
    id: int,
    *,
    version: int | Unset = UNSET,
    valid: bool | Unset = UNSET,
    alpha: float | Unset = UNSET,
    delta: float | Unset = UNSET,
    format_: Format | Unset = UNSET,

) -> dict[str, Any]:
    

    

    params: dict[str, Any] = {}

    params["version"] = version

    params["valid"] = valid

    params["alpha"] = alpha

    params["delta"] = delta

    json_format_: str | Unset = UNSET
    if not isinstance(format_, Unset):
        json_format_ = format_.value

    params["format"] = json_format_


    params = {k: v for k, v in params.items() if v is not UNSET and v is not None}


    _kwargs: dict[str, Any] = {
        "method": "get",
        "url": "/api/v1/tasks/{id}/template".format(id=quote(str(id), safe=""),),
        "params": params,
    }


    return _kwargs



def _parse_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Any | Problem | TemplateView | None:
    if response.status_code == 200:
        response_200 = TemplateView.from_dict(response.json())



        return response_200

    if response.status_code == 304:
        response_304 = cast(Any, None)
        return response_304

    if response.status_code == 400:
        response_400 = Problem.from_dict(response.json())



        return response_400

    if response.status_code == 401:
        response_401 = Problem.from_dict(response.json())



        return response_401

    if response.status_code == 403:
        response_403 = Problem.from_dict(response.json())



        return response_403

    if response.status_code == 404:
        response_404 = Problem.from_dict(response.json())



        return response_404

    if response.status_code == 422:
        response_422 = Problem.from_dict(response.json())



        return response_422

    if response.status_code == 429:
        response_429 = Problem.from_dict(response.json())



        return response_429

    if response.status_code == 503:
        response_503 = Problem.from_dict(response.json())



        return response_503

    if client.raise_on_unexpected_status:
        raise errors.UnexpectedStatus(response.status_code, response.content)
    else:
        return None


def _build_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Response[Any | Problem | TemplateView]:
    return Response(
        status_code=HTTPStatus(response.status_code),
        content=response.content,
        headers=response.headers,
        parsed=_parse_response(client=client, response=response),
    )


def sync_detailed(
    id: int,
    *,
    client: AuthenticatedClient,
    version: int | Unset = UNSET,
    valid: bool | Unset = UNSET,
    alpha: float | Unset = UNSET,
    delta: float | Unset = UNSET,
    format_: Format | Unset = UNSET,

) -> Response[Any | Problem | TemplateView]:
    """ The newest template of a task (or `?version=N`), with `ETag`; honours `If-None-Match`.
    As CSV (`?format=csv` or `Accept: text/csv`): one row per model with π, ψ, Φ,
    validity, K, the cluster's mean and covariance.

    Args:
        id (int):
        version (int | Unset):
        valid (bool | Unset):
        alpha (float | Unset):
        delta (float | Unset):
        format_ (Format | Unset): The format of an export.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Any | Problem | TemplateView]
     """


    kwargs = _get_kwargs(
        id=id,
version=version,
valid=valid,
alpha=alpha,
delta=delta,
format_=format_,

    )

    response = client.get_httpx_client().request(
        **kwargs,
    )

    return _build_response(client=client, response=response)

def sync(
    id: int,
    *,
    client: AuthenticatedClient,
    version: int | Unset = UNSET,
    valid: bool | Unset = UNSET,
    alpha: float | Unset = UNSET,
    delta: float | Unset = UNSET,
    format_: Format | Unset = UNSET,

) -> Any | Problem | TemplateView | None:
    """ The newest template of a task (or `?version=N`), with `ETag`; honours `If-None-Match`.
    As CSV (`?format=csv` or `Accept: text/csv`): one row per model with π, ψ, Φ,
    validity, K, the cluster's mean and covariance.

    Args:
        id (int):
        version (int | Unset):
        valid (bool | Unset):
        alpha (float | Unset):
        delta (float | Unset):
        format_ (Format | Unset): The format of an export.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Any | Problem | TemplateView
     """


    return sync_detailed(
        id=id,
client=client,
version=version,
valid=valid,
alpha=alpha,
delta=delta,
format_=format_,

    ).parsed

async def asyncio_detailed(
    id: int,
    *,
    client: AuthenticatedClient,
    version: int | Unset = UNSET,
    valid: bool | Unset = UNSET,
    alpha: float | Unset = UNSET,
    delta: float | Unset = UNSET,
    format_: Format | Unset = UNSET,

) -> Response[Any | Problem | TemplateView]:
    """ The newest template of a task (or `?version=N`), with `ETag`; honours `If-None-Match`.
    As CSV (`?format=csv` or `Accept: text/csv`): one row per model with π, ψ, Φ,
    validity, K, the cluster's mean and covariance.

    Args:
        id (int):
        version (int | Unset):
        valid (bool | Unset):
        alpha (float | Unset):
        delta (float | Unset):
        format_ (Format | Unset): The format of an export.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Any | Problem | TemplateView]
     """


    kwargs = _get_kwargs(
        id=id,
version=version,
valid=valid,
alpha=alpha,
delta=delta,
format_=format_,

    )

    response = await client.get_async_httpx_client().request(
        **kwargs
    )

    return _build_response(client=client, response=response)

async def asyncio(
    id: int,
    *,
    client: AuthenticatedClient,
    version: int | Unset = UNSET,
    valid: bool | Unset = UNSET,
    alpha: float | Unset = UNSET,
    delta: float | Unset = UNSET,
    format_: Format | Unset = UNSET,

) -> Any | Problem | TemplateView | None:
    """ The newest template of a task (or `?version=N`), with `ETag`; honours `If-None-Match`.
    As CSV (`?format=csv` or `Accept: text/csv`): one row per model with π, ψ, Φ,
    validity, K, the cluster's mean and covariance.

    Args:
        id (int):
        version (int | Unset):
        valid (bool | Unset):
        alpha (float | Unset):
        delta (float | Unset):
        format_ (Format | Unset): The format of an export.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Any | Problem | TemplateView
     """


    return (await asyncio_detailed(
        id=id,
client=client,
version=version,
valid=valid,
alpha=alpha,
delta=delta,
format_=format_,

    )).parsed
