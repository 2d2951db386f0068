""" Contains all the data models used in inputs/outputs """

from .bulk_result import BulkResult
from .completion import Completion
from .configuration_record import ConfigurationRecord
from .configuration_summary import ConfigurationSummary
from .configuration_view import ConfigurationView
from .created_environment import CreatedEnvironment
from .curve import Curve
from .curve_point import CurvePoint
from .dataset_selection import DatasetSelection
from .environment_change import EnvironmentChange
from .environment_record import EnvironmentRecord
from .environment_view import EnvironmentView
from .failed_dataset import FailedDataset
from .footprint import Footprint
from .format_ import Format
from .gap_stats import GapStats
from .get_datasets_response_200 import GetDatasetsResponse200
from .grounded_step import GroundedStep
from .hypothesis import Hypothesis
from .hypothesis_brief import HypothesisBrief
from .hypothesis_change import HypothesisChange
from .import_outcome import ImportOutcome
from .import_session_input import ImportSessionInput
from .item_record import ItemRecord
from .job_record import JobRecord
from .job_record_result_type_0 import JobRecordResultType0
from .k_method import KMethod
from .k_score import KScore
from .k_selection import KSelection
from .layout import Layout
from .learn_params import LearnParams
from .minted_token import MintedToken
from .model import Model
from .models_detail import ModelsDetail
from .models_view import ModelsView
from .move_input import MoveInput
from .move_result import MoveResult
from .named import Named
from .new_configuration import NewConfiguration
from .new_environment import NewEnvironment
from .new_item import NewItem
from .new_task import NewTask
from .new_token import NewToken
from .new_world import NewWorld
from .paged_environment_view import PagedEnvironmentView
from .paged_environment_view_items_item import PagedEnvironmentViewItemsItem
from .paged_item_record import PagedItemRecord
from .paged_item_record_items_item import PagedItemRecordItemsItem
from .paged_job_record import PagedJobRecord
from .paged_job_record_items_item import PagedJobRecordItemsItem
from .paged_job_record_items_item_result_type_0 import PagedJobRecordItemsItemResultType0
from .paged_snapshot_record import PagedSnapshotRecord
from .paged_snapshot_record_items_item import PagedSnapshotRecordItemsItem
from .paged_task_view import PagedTaskView
from .paged_task_view_items_item import PagedTaskViewItemsItem
from .paged_world_record import PagedWorldRecord
from .paged_world_record_items_item import PagedWorldRecordItemsItem
from .pair_state import PairState
from .param_change import ParamChange
from .param_change_from import ParamChangeFrom
from .param_change_to import ParamChangeTo
from .pin import Pin
from .pin_input import PinInput
from .place_request import PlaceRequest
from .place_request_items import PlaceRequestItems
from .place_response import PlaceResponse
from .placement_input import PlacementInput
from .placement_record import PlacementRecord
from .plan import Plan
from .plan_diff import PlanDiff
from .plan_kind import PlanKind
from .plan_request import PlanRequest
from .plan_request_items import PlanRequestItems
from .plan_step import PlanStep
from .plan_strategy import PlanStrategy
from .plan_view import PlanView
from .plans import Plans
from .poi import Poi
from .poi_input import PoiInput
from .pose import Pose
from .problem import Problem
from .pruned_dataset import PrunedDataset
from .ranked_surface import RankedSurface
from .ref_kind import RefKind
from .reference import Reference
from .removal import Removal
from .room import Room
from .room_input import RoomInput
from .session_record import SessionRecord
from .session_view import SessionView
from .snapshot_input import SnapshotInput
from .snapshot_record import SnapshotRecord
from .started_session import StartedSession
from .strategy import Strategy
from .suggestion import Suggestion
from .surface import Surface
from .surface_clock import SurfaceClock
from .surface_input import SurfaceInput
from .sweep_input import SweepInput
from .sweep_result import SweepResult
from .sweep_surface import SweepSurface
from .task_item import TaskItem
from .task_patch import TaskPatch
from .task_placement import TaskPlacement
from .task_record import TaskRecord
from .task_view import TaskView
from .template_diff import TemplateDiff
from .template_view import TemplateView
from .thesis_item import ThesisItem
from .thesis_placement import ThesisPlacement
from .token_record import TokenRecord
from .train_request import TrainRequest
from .version_summary import VersionSummary
from .who_am_i import WhoAmI
from .world_input import WorldInput
from .world_input_items import WorldInputItems
from .world_pose import WorldPose
from .world_record import WorldRecord
from .world_view import WorldView

__all__ = (
    "BulkResult",
    "Completion",
    "ConfigurationRecord",
    "ConfigurationSummary",
    "ConfigurationView",
    "CreatedEnvironment",
    "Curve",
    "CurvePoint",
    "DatasetSelection",
    "EnvironmentChange",
    "EnvironmentRecord",
    "EnvironmentView",
    "FailedDataset",
    "Footprint",
    "Format",
    "GapStats",
    "GetDatasetsResponse200",
    "GroundedStep",
    "Hypothesis",
    "HypothesisBrief",
    "HypothesisChange",
    "ImportOutcome",
    "ImportSessionInput",
    "ItemRecord",
    "JobRecord",
    "JobRecordResultType0",
    "KMethod",
    "KScore",
    "KSelection",
    "Layout",
    "LearnParams",
    "MintedToken",
    "Model",
    "ModelsDetail",
    "ModelsView",
    "MoveInput",
    "MoveResult",
    "Named",
    "NewConfiguration",
    "NewEnvironment",
    "NewItem",
    "NewTask",
    "NewToken",
    "NewWorld",
    "PagedEnvironmentView",
    "PagedEnvironmentViewItemsItem",
    "PagedItemRecord",
    "PagedItemRecordItemsItem",
    "PagedJobRecord",
    "PagedJobRecordItemsItem",
    "PagedJobRecordItemsItemResultType0",
    "PagedSnapshotRecord",
    "PagedSnapshotRecordItemsItem",
    "PagedTaskView",
    "PagedTaskViewItemsItem",
    "PagedWorldRecord",
    "PagedWorldRecordItemsItem",
    "PairState",
    "ParamChange",
    "ParamChangeFrom",
    "ParamChangeTo",
    "Pin",
    "PinInput",
    "PlacementInput",
    "PlacementRecord",
    "PlaceRequest",
    "PlaceRequestItems",
    "PlaceResponse",
    "Plan",
    "PlanDiff",
    "PlanKind",
    "PlanRequest",
    "PlanRequestItems",
    "Plans",
    "PlanStep",
    "PlanStrategy",
    "PlanView",
    "Poi",
    "PoiInput",
    "Pose",
    "Problem",
    "PrunedDataset",
    "RankedSurface",
    "Reference",
    "RefKind",
    "Removal",
    "Room",
    "RoomInput",
    "SessionRecord",
    "SessionView",
    "SnapshotInput",
    "SnapshotRecord",
    "StartedSession",
    "Strategy",
    "Suggestion",
    "Surface",
    "SurfaceClock",
    "SurfaceInput",
    "SweepInput",
    "SweepResult",
    "SweepSurface",
    "TaskItem",
    "TaskPatch",
    "TaskPlacement",
    "TaskRecord",
    "TaskView",
    "TemplateDiff",
    "TemplateView",
    "ThesisItem",
    "ThesisPlacement",
    "TokenRecord",
    "TrainRequest",
    "VersionSummary",
    "WhoAmI",
    "WorldInput",
    "WorldInputItems",
    "WorldPose",
    "WorldRecord",
    "WorldView",
)
