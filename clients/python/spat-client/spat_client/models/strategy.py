from enum import StrEnum

class Strategy(StrEnum):
    CONTEXT = "context"
    LAST_SEEN = "last_seen"
    MOST_FREQUENT = "most_frequent"
    RANDOM = "random"
    ROUTINE = "routine"
    TPM = "tpm"
    TP_RANDOM = "tp_random"

    def __str__(self) -> str:
        return str(self.value)
