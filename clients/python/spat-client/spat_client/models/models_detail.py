from enum import StrEnum

class ModelsDetail(StrEnum):
    TOD = "tod"

    def __str__(self) -> str:
        return str(self.value)
