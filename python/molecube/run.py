"""A run dir as data: its generations, individuals and trials as pandas data
frames, its creatures as molecube.Genome, read only.

A run is opened as molecube-view and `molecube-master serve` open it
(master/store/sqlite.cc): read only, never taking its lock, so a run that is
still going can be read while the master writes it, and a run dir on a
read-only disk can be read too.
"""
import dataclasses
import json
import os
import pathlib
import sqlite3
import urllib.parse

import pandas

from molecube import _molecube
from molecube._molecube import ExperimentConfig, Genome

__all__ = ["Campaign", "Individual", "Run"]


@dataclasses.dataclass
class Individual:
    """One creature of a run: its genome and what the run stored of it."""
    id: int
    generation: int   # the generation this row is from
    rank: int         # its rank in that generation (0: the best)
    born: int         # the generation it was made in
    fitness: float
    status: str
    metrics: dict
    parent_a: object  # an id, or None
    parent_b: object
    operator: object  # what made it, or None for the initial population
    genome: Genome


def _connect(db_path):
    """run.db read only. An immutable open would ignore a write-ahead log,
    so it is used only where a plain read-only open cannot work: a folder
    this user cannot write to, without the log's shared memory file."""
    folder = db_path.parent
    if os.access(folder, os.W_OK) or pathlib.Path(f"{db_path}-shm").exists():
        uri = f"file:{urllib.parse.quote(str(db_path))}?mode=ro"
    else:
        wal = pathlib.Path(f"{db_path}-wal")
        if wal.exists() and wal.stat().st_size > 0:
            raise OSError(f"{db_path}: its write-ahead log holds writes a read-only folder cannot "
                          "apply: open it where it can be written, or copy it with sqlite3 "
                          "run.db \".backup FILE\"")
        uri = f"file:{urllib.parse.quote(str(db_path))}?immutable=1"
    return sqlite3.connect(uri, uri=True)


def _with_metrics(frame):
    # The task's metrics (a JSON object per row) as columns of their own.
    if "metrics" not in frame.columns:
        return frame
    metrics = pandas.DataFrame([json.loads(m) for m in frame["metrics"]], index=frame.index)
    return pandas.concat([frame.drop(columns=["metrics"]), metrics], axis=1)


class Run:
    """The run in run_dir (molecube-master --run-dir), read only."""

    def __init__(self, run_dir):
        self.dir = pathlib.Path(run_dir)
        if not self.dir.is_dir():
            raise FileNotFoundError(f"{self.dir}: no such run dir")
        db_path = self.dir / "run.db"
        if not db_path.is_file():
            raise FileNotFoundError(f"{db_path}: no run.db: is {self.dir} a run dir?")
        self._db = _connect(db_path)
        try:
            self._open(db_path)
        except BaseException:
            self._db.close()
            raise

    def _open(self, db_path):
        try:
            version = self._db.execute("SELECT schema_version FROM run WHERE id = 1").fetchone()
        except sqlite3.DatabaseError as e:
            raise ValueError(f"{db_path}: not a molecube-evo run.db: {e}") from None
        if version is None:
            raise ValueError(f"{db_path}: its run table is empty")
        if version[0] != _molecube._RUN_SCHEMA_VERSION:
            raise ValueError(
                f"{db_path}: run.db schema {version[0]}, and this package reads schema "
                f"{_molecube._RUN_SCHEMA_VERSION} only: molecube-master report and serve, and "
                "molecube-view, read older run dirs (docs/run-store.md)")
        row = self._db.execute(
            "SELECT run_id, config, seed, build_id, started_at, physics_version, "
            "schema_version FROM run WHERE id = 1").fetchone()
        (self.run_id, config_text, self.seed, self.build_id, self.started_at,
         self.physics_version, self.schema_version) = row
        self.config = ExperimentConfig.from_text(config_text)

    def close(self):
        self._db.close()

    def __enter__(self):
        return self

    def __exit__(self, *_):
        self.close()

    def __repr__(self):
        return f"<molecube.Run {self.run_id}: {len(self.generations())} generations>"

    def _frame(self, sql, params=()):
        return pandas.read_sql_query(sql, self._db, params=params)

    def generations(self):
        """One row per completed generation: best, mean, median and worst
        fitness, simulations, wall time, ... (run.db's generation table)."""
        return self._frame("SELECT * FROM generation ORDER BY generation")

    def operators(self):
        """Per generation and operator: how many it made, how many fell back
        to another, and how many of its children were kept."""
        return self._frame("SELECT * FROM operator_stats ORDER BY generation, operator")

    def individuals(self, generation=None):
        """Every stored individual (or one generation's), in rank order, with
        the task's metrics as columns; the genome is creature(id)'s."""
        columns = ("generation, rank, id, born, hash, modules, fitness, status, reason, "
                   "parent_a, parent_b, operator, fallback, steps, metrics, welds, "
                   "sim_wall_ms, worker, fitness_spread")
        if generation is None:
            frame = self._frame(f"SELECT {columns} FROM individual ORDER BY generation, rank")
        else:
            frame = self._frame(f"SELECT {columns} FROM individual WHERE generation = ? "
                                "ORDER BY rank", (int(generation),))
        return _with_metrics(frame)

    def trials(self, generation=None):
        """Every stored trial of every individual (robust fitness), with the
        trial's metrics as columns and its drawn perturbation (JSON)."""
        sql = ("SELECT t.generation, t.rank, i.id, t.trial, t.fitness, t.status, t.reason, "
               "t.steps, t.metrics, t.welds, t.sim_wall_ms, t.worker, p.perturbation "
               "FROM individual_trial t JOIN individual i USING (generation, rank) "
               "LEFT JOIN trial p ON p.trial = t.trial")
        if generation is None:
            return _with_metrics(self._frame(sql + " ORDER BY t.generation, t.rank, t.trial"))
        return _with_metrics(self._frame(sql + " WHERE t.generation = ? ORDER BY t.rank, t.trial",
                                         (int(generation),)))

    def _individual(self, where, params, what):
        row = self._db.execute(
            "SELECT id, generation, rank, born, fitness, status, metrics, parent_a, parent_b, "
            f"operator, genome FROM individual WHERE {where} "
            "ORDER BY generation DESC, rank LIMIT 1", params).fetchone()
        if row is None:
            raise KeyError(f"{self.dir}: {what}")
        *fields, blob = row
        fields[6] = json.loads(fields[6])
        return Individual(*fields, genome=Genome.from_bytes(blob))

    def creature(self, id):
        """The individual of this id, as stored in the last generation that has it."""
        return self._individual("id = ?", (int(id),), f"no individual has id {id}")

    def best(self, generation=None):
        """Rank 0 of the last complete generation (or of `generation`): what
        report's best.pbtxt and molecube-view show."""
        if generation is None:
            last = self._db.execute("SELECT MAX(generation) FROM generation").fetchone()[0]
            if last is None:
                raise KeyError(f"{self.dir}: no generation is complete yet")
            generation = last
        return self._individual("generation = ? AND rank = 0", (int(generation),),
                                f"generation {generation} is not stored")

    def lineage(self, id):
        """The individual and all its ancestors, one row each as it was born
        (the generation it was made in), newest first: id, born, fitness,
        operator, parents."""
        seen, order, frontier = set(), [], [int(id)]
        self.creature(id)  # a KeyError for an id the run does not have
        while frontier:
            current = frontier.pop(0)
            if current in seen:
                continue
            seen.add(current)
            row = self._db.execute(
                "SELECT id, born, fitness, status, operator, parent_a, parent_b, modules, hash "
                "FROM individual WHERE id = ? ORDER BY generation LIMIT 1", (current,)).fetchone()
            if row is None:
                continue  # an ancestor of a generation no longer stored
            order.append(row)
            frontier += [p for p in row[5:7] if p is not None]
        frame = pandas.DataFrame(order, columns=["id", "born", "fitness", "status", "operator",
                                                 "parent_a", "parent_b", "modules", "hash"])
        for column in ("parent_a", "parent_b"):
            frame[column] = frame[column].astype("Int64")
        return frame.sort_values(["born", "id"], ascending=False, ignore_index=True)

    def archive(self):
        """A MAP-Elites run's archive at its last batch, rebuilt from the
        stored batches as `molecube-master report` rebuilds it: one row per
        occupied cell, with its bin on each axis (bin_<descriptor>) and its
        elite (id, born, fitness, modules, hash, and `genome`, a Genome).
        ValueError for a run of another algorithm."""
        cells, _ = _molecube._replay_archive(str(self.dir))
        frame = pandas.DataFrame(cells)
        if len(frame):
            frame["genome"] = [Genome.from_bytes(b) for b in frame["genome"]]
        return frame

    def archive_figures(self):
        """A MAP-Elites run's archive after every batch: cells occupied,
        coverage, QD score and digest, as report's qd.csv has them."""
        _, per_batch = _molecube._replay_archive(str(self.dir))
        return pandas.DataFrame(per_batch)

    @property
    def summary(self):
        """The run's identity and progress: run.db's run row, the generations
        completed and the best fitness so far, and summary.json's figures
        when the run has finished."""
        completed, best = self._db.execute(
            "SELECT COUNT(*), MAX(best) FROM generation").fetchone()
        out = {"run_id": self.run_id, "seed": self.seed, "build_id": self.build_id,
               "started_at": self.started_at, "physics_version": self.physics_version,
               "generations_completed": completed, "best_fitness": best,
               "finished": (self.dir / "summary.json").is_file()}
        if out["finished"]:
            out["summary_json"] = json.loads((self.dir / "summary.json").read_text())
        return out


class Campaign:
    """A campaign dir (molecube-master campaign --run-dir DIR): its runs,
    CONFIG-seed-S each, read only."""

    def __init__(self, campaign_dir):
        self.dir = pathlib.Path(campaign_dir)
        if not self.dir.is_dir():
            raise FileNotFoundError(f"{self.dir}: no such campaign dir")
        self._runs = {}
        for folder in sorted(self.dir.iterdir()):
            name = folder.name
            if "-seed-" in name and (folder / "run.db").is_file():
                config, seed = name.rsplit("-seed-", 1)
                self._runs[(config, int(seed))] = folder
        if not self._runs:
            raise FileNotFoundError(f"{self.dir}: no run dir in it (folders CONFIG-seed-S with "
                                    "a run.db)")

    def runs(self):
        """One row per run: its configuration, seed, dir, generations
        completed and best fitness so far."""
        rows = []
        for (config, seed), folder in sorted(self._runs.items()):
            with Run(folder) as run:
                summary = run.summary
            rows.append({"config": config, "seed": seed, "run_dir": str(folder),
                         "generations": summary["generations_completed"],
                         "best_fitness": summary["best_fitness"],
                         "finished": summary["finished"]})
        return pandas.DataFrame(rows)

    def run(self, config, seed):
        """That run, as a Run (close it, or use it in a with block)."""
        if (config, int(seed)) not in self._runs:
            raise KeyError(f"{self.dir}: no run {config}-seed-{seed} (it has "
                           f"{', '.join(f'{c}-seed-{s}' for c, s in sorted(self._runs))})")
        return Run(self._runs[(config, int(seed))])

    def generations(self):
        """Every run's generation frame, with its configuration and seed as
        the first columns."""
        frames = []
        for (config, seed), folder in sorted(self._runs.items()):
            with Run(folder) as run:
                frame = run.generations()
            frame.insert(0, "seed", seed)
            frame.insert(0, "config", config)
            frames.append(frame)
        return pandas.concat(frames, ignore_index=True)
