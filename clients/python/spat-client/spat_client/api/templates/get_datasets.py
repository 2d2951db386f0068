from http import HTTPStatus
from typing import Any, cast
from urllib.parse import quote

import httpx

from ...client import AuthenticatedClient, Client
from ...types import Response, UNSET
from ... import errors

from ...models.format_ import Format
from ...models.get_datasets_response_200 import GetDatasetsResponse200
from ...models.problem import Problem
from ...types import UNSET, Unset
from typing import cast



def _get_kwargs(
    id: int,
    *,
    version: int | Unset = UNSET,
    format_: Format | Unset = UNSET,

) -> dict[str, Any]:
    

    

    params: dict[str, Any] = {}

    params["version"] = version

    json_format_: str | Unset = UNSET
    if not isinstance(format_, Unset):
        json_format_ = format_.value

    params["format"] = json_format_


    params = {k: v for k, v in params.items() if v is not UNSET and v is not None}


    _kwargs: dict[str, Any] = {
        "method": "get",
        "url": "/api/v1/tasks/{id}/template/datasets".format(id=quote(str(id), safe=""),),
        "params": params,
    }


    return _kwargs



def _parse_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> GetDatasetsResponse200 | Problem | None:
    if response.status_code == 200:
        response_200 = GetDatasetsResponse200.from_dict(response.json())



        return response_200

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


def _build_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Response[GetDatasetsResponse200 | Problem]:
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
    format_: Format | Unset = UNSET,

) -> Response[GetDatasetsResponse200 | Problem]:
    """ The datasets of Alg. 2 behind a version, for plotting: points (x, y, θ in the reference
    frame), before flags, hard cluster labels, the components of the fit, and the pruned
    datasets. As CSV: one row per point (dataset, pose, before flag, session, label, K).

    Args:
        id (int):
        version (int | Unset):
        format_ (Format | Unset): The format of an export.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[GetDatasetsResponse200 | Problem]
     """


    kwargs = _get_kwargs(
        id=id,
version=version,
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
    format_: Format | Unset = UNSET,

) -> GetDatasetsResponse200 | Problem | None:
    """ The datasets of Alg. 2 behind a version, for plotting: points (x, y, θ in the reference
    frame), before flags, hard cluster labels, the components of the fit, and the pruned
    datasets. As CSV: one row per point (dataset, pose, before flag, session, label, K).

    Args:
        id (int):
        version (int | Unset):
        format_ (Format | Unset): The format of an export.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        GetDatasetsResponse200 | Problem
     """


    return sync_detailed(
        id=id,
client=client,
version=version,
format_=format_,

    ).parsed

async def asyncio_detailed(
    id: int,
    *,
    client: AuthenticatedClient,
    version: int | Unset = UNSET,
    format_: Format | Unset = UNSET,

) -> Response[GetDatasetsResponse200 | Problem]:
    """ The datasets of Alg. 2 behind a version, for plotting: points (x, y, θ in the reference
    frame), before flags, hard cluster labels, the components of the fit, and the pruned
    datasets. As CSV: one row per point (dataset, pose, before flag, session, label, K).

    Args:
        id (int):
        version (int | Unset):
        format_ (Format | Unset): The format of an export.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[GetDatasetsResponse200 | Problem]
     """


    kwargs = _get_kwargs(
        id=id,
version=version,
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
    format_: Format | Unset = UNSET,

) -> GetDatasetsResponse200 | Problem | None:
    """ The datasets of Alg. 2 behind a version, for plotting: points (x, y, θ in the reference
    frame), before flags, hard cluster labels, the components of the fit, and the pruned
    datasets. As CSV: one row per point (dataset, pose, before flag, session, label, K).

    Args:
        id (int):
        version (int | Unset):
        format_ (Format | Unset): The format of an export.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        GetDatasetsResponse200 | Problem
     """


    return (await asyncio_detailed(
        id=id,
client=client,
version=version,
format_=format_,

    )).parsed
