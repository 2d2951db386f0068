from http import HTTPStatus
from typing import Any, cast
from urllib.parse import quote

import httpx

from ...client import AuthenticatedClient, Client
from ...types import Response, UNSET
from ... import errors

from ...models.curve import Curve
from ...models.problem import Problem
from ...types import UNSET, Unset
from typing import cast
import datetime



def _get_kwargs(
    id: int,
    *,
    item: str | Unset = UNSET,
    surface: str | Unset = UNSET,
    from_: datetime.datetime | int | Unset = UNSET,
    to: datetime.datetime | int | Unset = UNSET,
    points: int | Unset = UNSET,

) -> dict[str, Any]:
    

    

    params: dict[str, Any] = {}

    params["item"] = item

    params["surface"] = surface

    json_from_: int | str | Unset
    if isinstance(from_, Unset):
        json_from_ = UNSET
    elif isinstance(from_, datetime.datetime):
        json_from_ = from_.isoformat()
    else:
        json_from_ = from_
    params["from"] = json_from_

    json_to: int | str | Unset
    if isinstance(to, Unset):
        json_to = UNSET
    elif isinstance(to, datetime.datetime):
        json_to = to.isoformat()
    else:
        json_to = to
    params["to"] = json_to

    params["points"] = points


    params = {k: v for k, v in params.items() if v is not UNSET and v is not None}


    _kwargs: dict[str, Any] = {
        "method": "get",
        "url": "/api/v1/environments/{id}/curve".format(id=quote(str(id), safe=""),),
        "params": params,
    }


    return _kwargs



def _parse_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Curve | Problem | None:
    if response.status_code == 200:
        response_200 = Curve.from_dict(response.json())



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


def _build_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Response[Curve | Problem]:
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
    from_: datetime.datetime | int | Unset = UNSET,
    to: datetime.datetime | int | Unset = UNSET,
    points: int | Unset = UNSET,

) -> Response[Curve | Problem]:
    """ The persistence curve P(t) = exp(−(t − t_{i,s})/μ) of one pair over a window, as chart
    points (thesis Fig. 7.1).

    Args:
        id (int):
        item (str | Unset):
        surface (str | Unset):
        from_ (datetime.datetime | int | Unset): Epoch milliseconds (an integer, 1970–2500) or an
            RFC 3339 date-time string with at most millisecond precision. Example: 1797400000000.
        to (datetime.datetime | int | Unset): Epoch milliseconds (an integer, 1970–2500) or an RFC
            3339 date-time string with at most millisecond precision. Example: 1797400000000.
        points (int | Unset):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Curve | Problem]
     """


    kwargs = _get_kwargs(
        id=id,
item=item,
surface=surface,
from_=from_,
to=to,
points=points,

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
    from_: datetime.datetime | int | Unset = UNSET,
    to: datetime.datetime | int | Unset = UNSET,
    points: int | Unset = UNSET,

) -> Curve | Problem | None:
    """ The persistence curve P(t) = exp(−(t − t_{i,s})/μ) of one pair over a window, as chart
    points (thesis Fig. 7.1).

    Args:
        id (int):
        item (str | Unset):
        surface (str | Unset):
        from_ (datetime.datetime | int | Unset): Epoch milliseconds (an integer, 1970–2500) or an
            RFC 3339 date-time string with at most millisecond precision. Example: 1797400000000.
        to (datetime.datetime | int | Unset): Epoch milliseconds (an integer, 1970–2500) or an RFC
            3339 date-time string with at most millisecond precision. Example: 1797400000000.
        points (int | Unset):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Curve | Problem
     """


    return sync_detailed(
        id=id,
client=client,
item=item,
surface=surface,
from_=from_,
to=to,
points=points,

    ).parsed

async def asyncio_detailed(
    id: int,
    *,
    client: AuthenticatedClient,
    item: str | Unset = UNSET,
    surface: str | Unset = UNSET,
    from_: datetime.datetime | int | Unset = UNSET,
    to: datetime.datetime | int | Unset = UNSET,
    points: int | Unset = UNSET,

) -> Response[Curve | Problem]:
    """ The persistence curve P(t) = exp(−(t − t_{i,s})/μ) of one pair over a window, as chart
    points (thesis Fig. 7.1).

    Args:
        id (int):
        item (str | Unset):
        surface (str | Unset):
        from_ (datetime.datetime | int | Unset): Epoch milliseconds (an integer, 1970–2500) or an
            RFC 3339 date-time string with at most millisecond precision. Example: 1797400000000.
        to (datetime.datetime | int | Unset): Epoch milliseconds (an integer, 1970–2500) or an RFC
            3339 date-time string with at most millisecond precision. Example: 1797400000000.
        points (int | Unset):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Curve | Problem]
     """


    kwargs = _get_kwargs(
        id=id,
item=item,
surface=surface,
from_=from_,
to=to,
points=points,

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
    from_: datetime.datetime | int | Unset = UNSET,
    to: datetime.datetime | int | Unset = UNSET,
    points: int | Unset = UNSET,

) -> Curve | Problem | None:
    """ The persistence curve P(t) = exp(−(t − t_{i,s})/μ) of one pair over a window, as chart
    points (thesis Fig. 7.1).

    Args:
        id (int):
        item (str | Unset):
        surface (str | Unset):
        from_ (datetime.datetime | int | Unset): Epoch milliseconds (an integer, 1970–2500) or an
            RFC 3339 date-time string with at most millisecond precision. Example: 1797400000000.
        to (datetime.datetime | int | Unset): Epoch milliseconds (an integer, 1970–2500) or an RFC
            3339 date-time string with at most millisecond precision. Example: 1797400000000.
        points (int | Unset):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Curve | Problem
     """


    return (await asyncio_detailed(
        id=id,
client=client,
item=item,
surface=surface,
from_=from_,
to=to,
points=points,

    )).parsed
