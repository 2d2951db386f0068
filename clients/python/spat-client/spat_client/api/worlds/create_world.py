from http import HTTPStatus
from typing import Any, cast
from urllib.parse import quote

import httpx

from ...client import AuthenticatedClient, Client
from ...types import Response, UNSET
from ... import errors

from ...models.new_world import NewWorld
from ...models.problem import Problem
from ...models.world_record import WorldRecord
from typing import cast



def _get_kwargs(
    *,
    body: NewWorld,

) -> dict[str, Any]:
    headers: dict[str, Any] = {}


    

    

    _kwargs: dict[str, Any] = {
        "method": "post",
        "url": "/api/v1/worlds",
    }

    _kwargs["json"] = body.to_dict()

    headers["Content-Type"] = "application/json"

    _kwargs["headers"] = headers
    return _kwargs



def _parse_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Problem | WorldRecord | None:
    if response.status_code == 201:
        response_201 = WorldRecord.from_dict(response.json())



        return response_201

    if response.status_code == 400:
        response_400 = Problem.from_dict(response.json())



        return response_400

    if response.status_code == 401:
        response_401 = Problem.from_dict(response.json())



        return response_401

    if response.status_code == 403:
        response_403 = Problem.from_dict(response.json())



        return response_403

    if response.status_code == 409:
        response_409 = Problem.from_dict(response.json())



        return response_409

    if response.status_code == 413:
        response_413 = Problem.from_dict(response.json())



        return response_413

    if response.status_code == 415:
        response_415 = Problem.from_dict(response.json())



        return response_415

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


def _build_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Response[Problem | WorldRecord]:
    return Response(
        status_code=HTTPStatus(response.status_code),
        content=response.content,
        headers=response.headers,
        parsed=_parse_response(client=client, response=response),
    )


def sync_detailed(
    *,
    client: AuthenticatedClient,
    body: NewWorld,

) -> Response[Problem | WorldRecord]:
    """ Create a world with its configurations.

    Args:
        body (NewWorld): A world to create: a name and its configurations, or the thesis's world
            JSON (one
            configuration's `rooms`, optionally with a `name`). What `GET /api/v1/worlds/{id}`
            returns can be posted back as is (`id`, `created_at` and the configurations' ids are
            ignored).

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Problem | WorldRecord]
     """


    kwargs = _get_kwargs(
        body=body,

    )

    response = client.get_httpx_client().request(
        **kwargs,
    )

    return _build_response(client=client, response=response)

def sync(
    *,
    client: AuthenticatedClient,
    body: NewWorld,

) -> Problem | WorldRecord | None:
    """ Create a world with its configurations.

    Args:
        body (NewWorld): A world to create: a name and its configurations, or the thesis's world
            JSON (one
            configuration's `rooms`, optionally with a `name`). What `GET /api/v1/worlds/{id}`
            returns can be posted back as is (`id`, `created_at` and the configurations' ids are
            ignored).

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Problem | WorldRecord
     """


    return sync_detailed(
        client=client,
body=body,

    ).parsed

async def asyncio_detailed(
    *,
    client: AuthenticatedClient,
    body: NewWorld,

) -> Response[Problem | WorldRecord]:
    """ Create a world with its configurations.

    Args:
        body (NewWorld): A world to create: a name and its configurations, or the thesis's world
            JSON (one
            configuration's `rooms`, optionally with a `name`). What `GET /api/v1/worlds/{id}`
            returns can be posted back as is (`id`, `created_at` and the configurations' ids are
            ignored).

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Problem | WorldRecord]
     """


    kwargs = _get_kwargs(
        body=body,

    )

    response = await client.get_async_httpx_client().request(
        **kwargs
    )

    return _build_response(client=client, response=response)

async def asyncio(
    *,
    client: AuthenticatedClient,
    body: NewWorld,

) -> Problem | WorldRecord | None:
    """ Create a world with its configurations.

    Args:
        body (NewWorld): A world to create: a name and its configurations, or the thesis's world
            JSON (one
            configuration's `rooms`, optionally with a `name`). What `GET /api/v1/worlds/{id}`
            returns can be posted back as is (`id`, `created_at` and the configurations' ids are
            ignored).

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Problem | WorldRecord
     """


    return (await asyncio_detailed(
        client=client,
body=body,

    )).parsed
