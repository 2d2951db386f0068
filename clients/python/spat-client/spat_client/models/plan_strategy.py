from enum import StrEnum

class PlanStrategy(StrEnum):
    GREEDY = "greedy"
    OPTIMAL = "optimal"

    def __str__(self) -> str:
        return str(self.value)
