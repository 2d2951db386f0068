from enum import StrEnum

class PlanKind(StrEnum):
    GREEDY = "greedy"
    OPTIMAL = "optimal"

    def __str__(self) -> str:
        return str(self.value)
