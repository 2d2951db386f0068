from enum import StrEnum

class RefKind(StrEnum):
    ITEM = "item"
    POI = "poi"
    SURFACE = "surface"

    def __str__(self) -> str:
        return str(self.value)
