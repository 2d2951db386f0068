from http import HTTPStatus
from typing import Any, cast
from urllib.parse import quote

import httpx

from ...client import AuthenticatedClient, Client
from ...types import Response, UNSET
from ... import errors

from ...models.format_ import Format
from ...models.plan_strategy import PlanStrategy
from ...models.plan_view import PlanView
from ...models.problem import Problem
from ...types import UNSET, Unset
from typing import cast



def _get_kwargs(
    id: int,
    *,
    strategy: PlanStrategy | Unset = UNSET,
    alpha: float | Unset = UNSET,
    delta: float | Unset = UNSET,
    version: int | Unset = UNSET,
    configuration_id: int | Unset = UNSET,
    format_: Format | Unset = UNSET,

) -> dict[str, Any]:
    

    

    params: dict[str, Any] = {}

    json_strategy: str | Unset = UNSET
    if not isinstance(strategy, Unset):
        json_strategy = strategy.value

    params["strategy"] = json_strategy

    params["alpha"] = alpha

    params["delta"] = delta

    params["version"] = version

    params["configuration_id"] = configuration_id

    json_format_: str | Unset = UNSET
    if not isinstance(format_, Unset):
        json_format_ = format_.value

    params["format"] = json_format_


    params = {k: v for k, v in params.items() if v is not UNSET and v is not None}


    _kwargs: dict[str, Any] = {
        "method": "get",
        "url": "/api/v1/tasks/{id}/plan".format(id=quote(str(id), safe=""),),
        "params": params,
    }


    return _kwargs



def _parse_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> PlanView | Problem | None:
    if response.status_code == 200:
        response_200 = PlanView.from_dict(response.json())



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


def _build_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Response[PlanView | Problem]:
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
    strategy: PlanStrategy | Unset = UNSET,
    alpha: float | Unset = UNSET,
    delta: float | Unset = UNSET,
    version: int | Unset = UNSET,
    configuration_id: int | Unset = UNSET,
    format_: Format | Unset = UNSET,

) -> Response[PlanView | Problem]:
    """ The execution order (Alg. 3 greedy or Alg. 4 optimal) with cost and fallback flag. As
    CSV (`?format=csv` or `Accept: text/csv`): one row per step.

    Args:
        id (int):
        strategy (PlanStrategy | Unset): Which planner orders the steps.
        alpha (float | Unset):
        delta (float | Unset):
        version (int | Unset):
        configuration_id (int | Unset):
        format_ (Format | Unset): The format of an export.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[PlanView | Problem]
     """


    kwargs = _get_kwargs(
        id=id,
strategy=strategy,
alpha=alpha,
delta=delta,
version=version,
configuration_id=configuration_id,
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
    strategy: PlanStrategy | Unset = UNSET,
    alpha: float | Unset = UNSET,
    delta: float | Unset = UNSET,
    version: int | Unset = UNSET,
    configuration_id: int | Unset = UNSET,
    format_: Format | Unset = UNSET,

) -> PlanView | Problem | None:
    """ The execution order (Alg. 3 greedy or Alg. 4 optimal) with cost and fallback flag. As
    CSV (`?format=csv` or `Accept: text/csv`): one row per step.

    Args:
        id (int):
        strategy (PlanStrategy | Unset): Which planner orders the steps.
        alpha (float | Unset):
        delta (float | Unset):
        version (int | Unset):
        configuration_id (int | Unset):
        format_ (Format | Unset): The format of an export.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        PlanView | Problem
     """


    return sync_detailed(
        id=id,
client=client,
strategy=strategy,
alpha=alpha,
delta=delta,
version=version,
configuration_id=configuration_id,
format_=format_,

    ).parsed

async def asyncio_detailed(
    id: int,
    *,
    client: AuthenticatedClient,
    strategy: PlanStrategy | Unset = UNSET,
    alpha: float | Unset = UNSET,
    delta: float | Unset = UNSET,
    version: int | Unset = UNSET,
    configuration_id: int | Unset = UNSET,
    format_: Format | Unset = UNSET,

) -> Response[PlanView | Problem]:
    """ The execution order (Alg. 3 greedy or Alg. 4 optimal) with cost and fallback flag. As
    CSV (`?format=csv` or `Accept: text/csv`): one row per step.

    Args:
        id (int):
        strategy (PlanStrategy | Unset): Which planner orders the steps.
        alpha (float | Unset):
        delta (float | Unset):
        version (int | Unset):
        configuration_id (int | Unset):
        format_ (Format | Unset): The format of an export.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[PlanView | Problem]
     """


    kwargs = _get_kwargs(
        id=id,
strategy=strategy,
alpha=alpha,
delta=delta,
version=version,
configuration_id=configuration_id,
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
    strategy: PlanStrategy | Unset = UNSET,
    alpha: float | Unset = UNSET,
    delta: float | Unset = UNSET,
    version: int | Unset = UNSET,
    configuration_id: int | Unset = UNSET,
    format_: Format | Unset = UNSET,

) -> PlanView | Problem | None:
    """ The execution order (Alg. 3 greedy or Alg. 4 optimal) with cost and fallback flag. As
    CSV (`?format=csv` or `Accept: text/csv`): one row per step.

    Args:
        id (int):
        strategy (PlanStrategy | Unset): Which planner orders the steps.
        alpha (float | Unset):
        delta (float | Unset):
        version (int | Unset):
        configuration_id (int | Unset):
        format_ (Format | Unset): The format of an export.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        PlanView | Problem
     """


    return (await asyncio_detailed(
        id=id,
client=client,
strategy=strategy,
alpha=alpha,
delta=delta,
version=version,
configuration_id=configuration_id,
format_=format_,

    )).parsed
