"""The learned simulator's approximators: one visual RBFN and three haptic RBFNs.

As in the study: the visual approximator maps a push ``[theta, alpha, P_l]``
to the object's rotation ``V_r`` (roll, pitch, yaw; deg); three haptic
approximators map it to the pressures ``pk1, pk2, pk4`` (PDC counts) of the
pusher, the fixed support and the spring support.
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd
import torch

from ..files import file_sha256, write_bytes_atomic, write_json_atomic
from ..study import HAPTIC
from .crossval import Search, folds, scores, search_rbfns
from .rbfn import RBFN, finetune, fit_rbfns

INPUTS = ("theta_deg", "alpha_deg", "length_mm")
VISUAL = ("roll_deg", "pitch_deg", "yaw_deg")
APPROXIMATORS: dict[str, tuple[str, ...]] = {
    "visual": VISUAL,
    **{name: (name,) for name in HAPTIC},
}
"""Approximator name -> the data columns it predicts."""


class SurrogateFileError(ValueError):
    """A saved simulator that is damaged or does not match its card; names the fix."""


@dataclass
class Surrogate:
    """The four fitted approximators and what they were fitted on.

    ``low``/``high`` ``(3,)``: the input range the networks are trusted on
    (theta, alpha in deg; P_l in mm, from 0: a zero push is no push).
    ``pk_ref`` ``(3,)``: pK' of the initial stable grasp, PDC counts.
    """

    models: dict[str, RBFN]
    low: np.ndarray
    high: np.ndarray
    pk_ref: np.ndarray
    card: dict = field(default_factory=dict)

    def visual(self, x: torch.Tensor) -> torch.Tensor:
        """V_r ``(B, 3)`` (roll, pitch, yaw; deg) of push parameters ``(B, 3)``."""
        return self.models["visual"](x)

    def haptic(self, x: torch.Tensor) -> torch.Tensor:
        """pK ``(B, 3)`` (pk1, pk2, pk4; PDC) of push parameters ``(B, 3)``."""
        return torch.cat([self.models[name](x) for name in HAPTIC], dim=-1)

    def save(self, directory: Path) -> None:
        """``rbfn.pt`` (tensors only) and ``rbfn_card.json`` (inputs, units, ranges, CV scores)."""
        tensors = {
            f"{name}.{key}": value.detach().clone()
            for name, model in self.models.items()
            for key, value in model.state_dict().items()
        }
        tensors.update(
            low=torch.as_tensor(self.low),
            high=torch.as_tensor(self.high),
            pk_ref=torch.as_tensor(self.pk_ref),
        )
        import io

        buffer = io.BytesIO()
        torch.save(tensors, buffer)
        weights = buffer.getvalue()
        self.card["weights_sha256"] = hashlib.sha256(weights).hexdigest()
        write_bytes_atomic(Path(directory) / "rbfn.pt", weights)
        write_json_atomic(Path(directory) / "rbfn_card.json", self.card)

    @classmethod
    def load(cls, directory: Path) -> Surrogate:
        """Load a saved surrogate (``weights_only=True``: tensors, no pickled code)."""
        directory = Path(directory)
        missing = [n for n in ("rbfn.pt", "rbfn_card.json") if not (directory / n).is_file()]
        if missing:
            raise FileNotFoundError(
                f"no fitted RBFN simulator in {directory} (missing {', '.join(missing)}): "
                "run `pushpath reproduce --only 03` to fit it"
            )
        refit = "refit it with `pushpath reproduce --only 03 --force`"
        try:
            card = json.loads((directory / "rbfn_card.json").read_text())
        except json.JSONDecodeError as error:
            raise SurrogateFileError(
                f"{directory / 'rbfn_card.json'} is not valid JSON ({error}): {refit}"
            ) from None
        recorded, actual = card.get("weights_sha256"), file_sha256(directory / "rbfn.pt")
        if recorded != actual:
            raise SurrogateFileError(
                f"{directory / 'rbfn.pt'} does not match its card (sha256 {actual[:12]}..., "
                f"card says {str(recorded)[:12]}...): the file is damaged or from another "
                f"fit; {refit}"
            )
        tensors = torch.load(directory / "rbfn.pt", weights_only=True)
        models = {}
        for name, outputs in APPROXIMATORS.items():
            state = {k.split(".", 1)[1]: v for k, v in tensors.items() if k.startswith(name + ".")}
            model = RBFN(state["centres"], 1.0, len(outputs), state["low"], state["high"])
            model.load_state_dict(state)
            models[name] = model.requires_grad_(False)
        return cls(
            models, tensors["low"].numpy(), tensors["high"].numpy(), tensors["pk_ref"].numpy(), card
        )


def anchor_rows(frame: pd.DataFrame, pk_ref: np.ndarray) -> pd.DataFrame:
    """Zero-length pushes, one per measured direction: V_r = 0 and pK = pK' exactly.

    A push of length 0 is no push (the scene's tests check it changes nothing);
    these rows pin the networks at the state every episode starts from, which
    lies below the shortest measured push.
    """
    directions = frame[["theta_deg", "alpha_deg"]].drop_duplicates().reset_index(drop=True)
    anchors = directions.assign(length_mm=0.0)
    for column in VISUAL:
        anchors[column] = 0.0
    for column, value in zip(HAPTIC, pk_ref, strict=True):
        anchors[column] = float(value)
    return anchors


@dataclass
class FitReport:
    """Everything the fit measured, for notebook 03."""

    searches: dict[str, Search]
    scores: pd.DataFrame
    """Held-out RMSE and R^2 per output: columns ``approximator, output, rmse, r2``."""
    held_out: pd.DataFrame
    """Measured and held-out predicted value per valid push and output."""


@dataclass(frozen=True)
class TrainingSet:
    """What every simulator is fitted on: the valid pushes and the zero-push anchors.

    ``x`` ``(N, 3)`` and ``x_anchor`` ``(M, 3)``: push parameters (deg, deg, mm);
    ``low``/``high`` ``(3,)``: the trusted input range (P_l from 0).
    """

    valid: pd.DataFrame
    anchors: pd.DataFrame
    x: np.ndarray
    x_anchor: np.ndarray
    low: np.ndarray
    high: np.ndarray

    def targets(self, columns) -> tuple[np.ndarray, np.ndarray]:
        """Measured ``(N, K)`` and anchor ``(M, K)`` values of ``columns``."""
        return (
            self.valid[list(columns)].to_numpy(float),
            self.anchors[list(columns)].to_numpy(float),
        )

    def folds(self, n_folds: int, seed: int) -> list[tuple[np.ndarray, np.ndarray]]:
        """The push-grouped folds of the measured pushes (anchors are never held out)."""
        return folds(self.x, n_folds, seed)


def training_set(frame: pd.DataFrame, pk_ref: np.ndarray) -> TrainingSet:
    """The :class:`TrainingSet` of a density-push frame (INPUTS, VISUAL, HAPTIC, ``valid``).

    Refuses a frame without valid pushes or with NaN/inf in them, naming the fix.
    """
    valid = frame[frame["valid"].astype(bool)].reset_index(drop=True)
    if valid.empty:
        raise ValueError(
            "no valid pushes to fit the simulator on: rerun step 02 and check "
            "its invalid-push reasons"
        )
    values = valid[list(INPUTS) + list(VISUAL) + list(HAPTIC)].to_numpy(dtype=float)
    if not np.isfinite(values).all():
        raise ValueError(
            "NaN or inf in the valid pushes' inputs or outputs: the data set is "
            "corrupt; regenerate it with `pushpath reproduce --only 02 --force`"
        )
    anchors = anchor_rows(valid, pk_ref)
    x = valid[list(INPUTS)].to_numpy(float)
    low = np.array([x[:, 0].min(), x[:, 1].min(), 0.0])
    return TrainingSet(valid, anchors, x, anchors[list(INPUTS)].to_numpy(float), low, x.max(0))


def simulator_card(data: TrainingSet, pk_ref: np.ndarray, data_hash: str, **extra) -> dict:
    """The card every simulator carries: inputs, outputs, units, pK', data, then ``extra``."""
    return {
        "inputs": {
            "names": list(INPUTS),
            "units": ["deg", "deg", "mm"],
            "low": data.low.tolist(),
            "high": data.high.tolist(),
        },
        "outputs": {name: list(columns) for name, columns in APPROXIMATORS.items()},
        "units": {"visual": "deg (rotation vector)", "haptic": "PDC counts"},
        "pk_ref": [float(v) for v in pk_ref],
        **extra,
        "n_valid_pushes": len(data.valid),
        "data_hash": data_hash,
    }


def fit_surrogate(
    frame: pd.DataFrame, pk_ref: np.ndarray, rbfn_cfg, data_hash: str = ""
) -> tuple[Surrogate, FitReport]:
    """Fit the four approximators on the valid pushes of ``frame``, hyper-parameters by CV.

    ``frame`` has the density-push columns (INPUTS, VISUAL, HAPTIC, ``valid``).
    Zero-push anchor rows join every training set; scores are on measured pushes only.
    """
    training = training_set(frame, pk_ref)
    data = anchored_data(training, rbfn_cfg.folds, rbfn_cfg.fit_seed)
    searches = search_rbfns_anchored(data, rbfn_cfg)
    x, score_rows, held_rows = data.x[: data.n_measured], [], []
    for name, columns in APPROXIMATORS.items():
        y, held_out = data.targets[name][: data.n_measured], searches[name].held_out
        score_rows.append(scores(y, held_out, list(columns)).assign(approximator=name))
        for k, column in enumerate(columns):
            held_rows.append(
                pd.DataFrame(
                    {
                        **{c: x[:, i] for i, c in enumerate(INPUTS)},
                        "output": column,
                        "measured": y[:, k],
                        "predicted": held_out[:, k],
                    }
                )
            )
    hypers = {name: search.best for name, search in searches.items()}
    models = fit_rbfns(data.x, data.targets, hypers, data.low, data.high, rbfn_cfg.fit_seed)
    for name, model in models.items():
        finetune(model, data.x, data.targets[name], hypers[name].ridge, rbfn_cfg.finetune_epochs)
        model.requires_grad_(False)
    table = pd.concat(score_rows, ignore_index=True)[["approximator", "output", "rmse", "r2"]]
    card = simulator_card(
        training,
        pk_ref,
        data_hash,
        hyper={name: vars(s.best) for name, s in searches.items()},
        cv_scores=table.to_dict(orient="records"),
    )
    surrogate = Surrogate(models, data.low, data.high, np.asarray(pk_ref, float), card)
    return surrogate, FitReport(searches, table, pd.concat(held_rows, ignore_index=True))


def with_anchors(predict, x_anchor: np.ndarray, y_anchor: np.ndarray):
    """A fit-and-predict that always trains on the anchor rows too."""

    def anchored(x_train, y_train, x_test):
        return predict(np.vstack([x_train, x_anchor]), np.vstack([y_train, y_anchor]), x_test)

    return anchored


@dataclass(frozen=True)
class AnchoredData:
    """The valid pushes, then their zero-push anchor rows, and push-grouped folds."""

    x: np.ndarray
    """``(N + A, 3)`` push parameters: the N measured pushes, then the A anchors."""
    targets: dict[str, np.ndarray]
    """Approximator -> its outputs ``(N + A, K)``, rows as in ``x``."""
    n_measured: int
    splits: list[tuple[np.ndarray, np.ndarray]]
    """(train, test) index pairs: every anchor is in every training set, tests are measured."""
    low: np.ndarray
    high: np.ndarray
    """``(3,)`` each: the input range the networks are trusted on (P_l from 0)."""


def anchored_data(training: TrainingSet, n_folds: int, seed: int) -> AnchoredData:
    """:class:`AnchoredData` of a :class:`TrainingSet`: its pushes, then its anchors."""
    x_all = np.vstack([training.x, training.x_anchor])
    targets = {name: np.vstack(training.targets(c)) for name, c in APPROXIMATORS.items()}
    anchor_index = np.arange(len(training.x), len(x_all))
    splits = [
        (np.concatenate([train, anchor_index]), test)
        for train, test in training.folds(n_folds, seed)
    ]
    return AnchoredData(x_all, targets, len(training.x), splits, training.low, training.high)


def search_rbfns_anchored(data: AnchoredData, rbfn_cfg) -> dict[str, Search]:
    """:func:`search_rbfns` of every approximator on ``data``'s folds, scoring measured rows."""
    return search_rbfns(
        data.x,
        data.targets,
        data.splits,
        data.low,
        data.high,
        rbfn_cfg.centre_counts,
        rbfn_cfg.betas,
        rbfn_cfg.ridges,
        rbfn_cfg.fit_seed,
        n_scored=data.n_measured,
        finetune_epochs=rbfn_cfg.finetune_epochs,
    )
