from enum import StrEnum

class KMethod(StrEnum):
    BIC = "bic"
    CV_ONE_SE = "cv_one_se"
    NOISE_BIC = "noise_bic"
    NOISE_CV = "noise_cv"
    THESIS_CV = "thesis_cv"

    def __str__(self) -> str:
        return str(self.value)
