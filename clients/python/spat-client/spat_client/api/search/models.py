from http import HTTPStatus
from typing import Any, cast
from urllib.parse import quote

import httpx

from ...client import AuthenticatedClient, Client
from ...types import Response, UNSET
from ... import errors

from ...models.models_detail import ModelsDetail
from ...models.models_view import ModelsView
from ...models.problem import Problem
from ...types import UNSET, Unset
from typing import cast



def _get_kwargs(
    id: int,
    *,
    item: str | Unset = UNSET,
    surface: str | Unset = UNSET,
    detail: ModelsDetail | Unset = UNSET,
    offset: int | Unset = UNSET,
    limit: int | Unset = UNSET,

) -> dict[str, Any]:
    

    

    params: dict[str, Any] = {}

    params["item"] = item

    params["surface"] = surface

    json_detail: str | Unset = UNSET
    if not isinstance(detail, Unset):
        json_detail = detail.value

    params["detail"] = json_detail

    params["offset"] = offset

    params["limit"] = limit


    params = {k: v for k, v in params.items() if v is not UNSET and v is not None}


    _kwargs: dict[str, Any] = {
        "method": "get",
        "url": "/api/v1/environments/{id}/models".format(id=quote(str(id), safe=""),),
        "params": params,
    }


    return _kwargs



def _parse_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> ModelsView | Problem | None:
    if response.status_code == 200:
        response_200 = ModelsView.from_dict(response.json())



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


def _build_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Response[ModelsView | Problem]:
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
    item: str | Unset = UNSET,
    surface: str | Unset = UNSET,
    detail: ModelsDetail | Unset = UNSET,
    offset: int | Unset = UNSET,
    limit: int | Unset = UNSET,

) -> Response[ModelsView | Problem]:
    """ Pair models (first/last seen, presence, μ and its history) of an environment.

    Args:
        id (int):
        item (str | Unset):
        surface (str | Unset):
        detail (ModelsDetail | Unset): Extra detail of `GET …/models`.
        offset (int | Unset):
        limit (int | Unset):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[ModelsView | Problem]
     """


    kwargs = _get_kwargs(
        id=id,
item=item,
surface=surface,
detail=detail,
offset=offset,
limit=limit,

    )

    response = client.get_httpx_client().request(
        **kwargs,
    )

    return _build_response(client=client, response=response)

def sync(
    id: int,
    *,
    client: AuthenticatedClient,
    item: str | Unset = UNSET,
    surface: str | Unset = UNSET,
    detail: ModelsDetail | Unset = UNSET,
    offset: int | Unset = UNSET,
    limit: int | Unset = UNSET,

) -> ModelsView | Problem | None:
    """ Pair models (first/last seen, presence, μ and its history) of an environment.

    Args:
        id (int):
        item (str | Unset):
        surface (str | Unset):
        detail (ModelsDetail | Unset): Extra detail of `GET …/models`.
        offset (int | Unset):
        limit (int | Unset):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        ModelsView | Problem
     """


    return sync_detailed(
        id=id,
client=client,
item=item,
surface=surface,
detail=detail,
offset=offset,
limit=limit,

    ).parsed

async def asyncio_detailed(
    id: int,
    *,
    client: AuthenticatedClient,
    item: str | Unset = UNSET,
    surface: str | Unset = UNSET,
    detail: ModelsDetail | Unset = UNSET,
    offset: int | Unset = UNSET,
    limit: int | Unset = UNSET,

) -> Response[ModelsView | Problem]:
    """ Pair models (first/last seen, presence, μ and its history) of an environment.

    Args:
        id (int):
        item (str | Unset):
        surface (str | Unset):
        detail (ModelsDetail | Unset): Extra detail of `GET …/models`.
        offset (int | Unset):
        limit (int | Unset):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[ModelsView | Problem]
     """


    kwargs = _get_kwargs(
        id=id,
item=item,
surface=surface,
detail=detail,
offset=offset,
limit=limit,

    )

    response = await client.get_async_httpx_client().request(
        **kwargs
    )

    return _build_response(client=client, response=response)

async def asyncio(
    id: int,
    *,
    client: AuthenticatedClient,
    item: str | Unset = UNSET,
    surface: str | Unset = UNSET,
    detail: ModelsDetail | Unset = UNSET,
    offset: int | Unset = UNSET,
    limit: int | Unset = UNSET,

) -> ModelsView | Problem | None:
    """ Pair models (first/last seen, presence, μ and its history) of an environment.

    Args:
        id (int):
        item (str | Unset):
        surface (str | Unset):
        detail (ModelsDetail | Unset): Extra detail of `GET …/models`.
        offset (int | Unset):
        limit (int | Unset):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        ModelsView | Problem
     """


    return (await asyncio_detailed(
        id=id,
client=client,
item=item,
surface=surface,
detail=detail,
offset=offset,
limit=limit,

    )).parsed
