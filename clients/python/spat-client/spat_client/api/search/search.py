from http import HTTPStatus
from typing import Any, cast
from urllib.parse import quote

import httpx

from ...client import AuthenticatedClient, Client
from ...types import Response, UNSET
from ... import errors

from ...models.problem import Problem
from ...models.strategy import Strategy
from ...models.suggestion import Suggestion
from ...types import UNSET, Unset
from typing import cast
import datetime



def _get_kwargs(
    id: int,
    *,
    item: str | Unset = UNSET,
    at: datetime.datetime | int | Unset = UNSET,
    strategy: Strategy | Unset = UNSET,
    seed: int | Unset = UNSET,
    limit: int | Unset = UNSET,

) -> dict[str, Any]:
    

    

    params: dict[str, Any] = {}

    params["item"] = item

    json_at: int | str | Unset
    if isinstance(at, Unset):
        json_at = UNSET
    elif isinstance(at, datetime.datetime):
        json_at = at.isoformat()
    else:
        json_at = at
    params["at"] = json_at

    json_strategy: str | Unset = UNSET
    if not isinstance(strategy, Unset):
        json_strategy = strategy.value

    params["strategy"] = json_strategy

    params["seed"] = seed

    params["limit"] = limit


    params = {k: v for k, v in params.items() if v is not UNSET and v is not None}


    _kwargs: dict[str, Any] = {
        "method": "get",
        "url": "/api/v1/environments/{id}/search".format(id=quote(str(id), safe=""),),
        "params": params,
    }


    return _kwargs



def _parse_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Problem | Suggestion | None:
    if response.status_code == 200:
        response_200 = Suggestion.from_dict(response.json())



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


def _build_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Response[Problem | Suggestion]:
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
    at: datetime.datetime | int | Unset = UNSET,
    strategy: Strategy | Unset = UNSET,
    seed: int | Unset = UNSET,
    limit: int | Unset = UNSET,

) -> Response[Problem | Suggestion]:
    """ Where to look for an item: every surface ranked by the chosen strategy (thesis Eq. 7.3
    for `tpm`), with P, μ (ms, `null` = ∞ or no model), t_{i,s} and the observation count;
    `suggestion` is the argmax.

    Args:
        id (int):
        item (str | Unset):
        at (datetime.datetime | int | Unset): Epoch milliseconds (an integer, 1970–2500) or an RFC
            3339 date-time string with at most millisecond precision. Example: 1797400000000.
        strategy (Strategy | Unset): How to rank the surfaces for an item.
        seed (int | Unset):
        limit (int | Unset):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Problem | Suggestion]
     """


    kwargs = _get_kwargs(
        id=id,
item=item,
at=at,
strategy=strategy,
seed=seed,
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
    at: datetime.datetime | int | Unset = UNSET,
    strategy: Strategy | Unset = UNSET,
    seed: int | Unset = UNSET,
    limit: int | Unset = UNSET,

) -> Problem | Suggestion | None:
    """ Where to look for an item: every surface ranked by the chosen strategy (thesis Eq. 7.3
    for `tpm`), with P, μ (ms, `null` = ∞ or no model), t_{i,s} and the observation count;
    `suggestion` is the argmax.

    Args:
        id (int):
        item (str | Unset):
        at (datetime.datetime | int | Unset): Epoch milliseconds (an integer, 1970–2500) or an RFC
            3339 date-time string with at most millisecond precision. Example: 1797400000000.
        strategy (Strategy | Unset): How to rank the surfaces for an item.
        seed (int | Unset):
        limit (int | Unset):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Problem | Suggestion
     """


    return sync_detailed(
        id=id,
client=client,
item=item,
at=at,
strategy=strategy,
seed=seed,
limit=limit,

    ).parsed

async def asyncio_detailed(
    id: int,
    *,
    client: AuthenticatedClient,
    item: str | Unset = UNSET,
    at: datetime.datetime | int | Unset = UNSET,
    strategy: Strategy | Unset = UNSET,
    seed: int | Unset = UNSET,
    limit: int | Unset = UNSET,

) -> Response[Problem | Suggestion]:
    """ Where to look for an item: every surface ranked by the chosen strategy (thesis Eq. 7.3
    for `tpm`), with P, μ (ms, `null` = ∞ or no model), t_{i,s} and the observation count;
    `suggestion` is the argmax.

    Args:
        id (int):
        item (str | Unset):
        at (datetime.datetime | int | Unset): Epoch milliseconds (an integer, 1970–2500) or an RFC
            3339 date-time string with at most millisecond precision. Example: 1797400000000.
        strategy (Strategy | Unset): How to rank the surfaces for an item.
        seed (int | Unset):
        limit (int | Unset):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Problem | Suggestion]
     """


    kwargs = _get_kwargs(
        id=id,
item=item,
at=at,
strategy=strategy,
seed=seed,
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
    at: datetime.datetime | int | Unset = UNSET,
    strategy: Strategy | Unset = UNSET,
    seed: int | Unset = UNSET,
    limit: int | Unset = UNSET,

) -> Problem | Suggestion | None:
    """ Where to look for an item: every surface ranked by the chosen strategy (thesis Eq. 7.3
    for `tpm`), with P, μ (ms, `null` = ∞ or no model), t_{i,s} and the observation count;
    `suggestion` is the argmax.

    Args:
        id (int):
        item (str | Unset):
        at (datetime.datetime | int | Unset): Epoch milliseconds (an integer, 1970–2500) or an RFC
            3339 date-time string with at most millisecond precision. Example: 1797400000000.
        strategy (Strategy | Unset): How to rank the surfaces for an item.
        seed (int | Unset):
        limit (int | Unset):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Problem | Suggestion
     """


    return (await asyncio_detailed(
        id=id,
client=client,
item=item,
at=at,
strategy=strategy,
seed=seed,
limit=limit,

    )).parsed
