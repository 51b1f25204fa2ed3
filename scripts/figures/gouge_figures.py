"""Shared pieces of gouge's figure scripts: reading the stage CSVs (columns by name)
and the HDF5 checkpoints, the config recorded in a checkpoint, one-line errors, and
writing a PNG only once everything has been read and drawn.

Bad input (missing file, wrong stage, missing column or dataset) raises FigureError;
`run(main)` prints it as one line naming the file and the column/dataset and exits 1,
before anything is written.
"""
import argparse
import os
import sys
import tomllib

import matplotlib

matplotlib.use("Agg")  # files only, no display
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

MM = 1e3  # m -> mm in the slice figures
MPA = 1e-6  # Pa -> MPa
DPI = 150


class FigureError(Exception):
    """Bad input: the message names the file and what is wrong with it."""


def run(main):
    """Calls main(), turning bad input into one line on stderr and exit code 1."""
    prog = os.path.basename(sys.argv[0])
    try:
        main()
    except FigureError as e:
        print(f"{prog}: error: {e}", file=sys.stderr)
        sys.exit(1)
    except OSError as e:  # a folder that cannot be written, a full disk
        print(f"{prog}: error: {e.filename or ''}: {e.strerror or e}", file=sys.stderr)
        sys.exit(1)


class _Help(argparse.RawDescriptionHelpFormatter):
    """Help that shows an option's default only when it has a real one."""

    def _get_help_string(self, action):
        text = action.help or ""
        if action.default not in (None, False, [], argparse.SUPPRESS) and "%(default)" not in text:
            text += " (default: %(default)s)"
        return text


class _Parser(argparse.ArgumentParser):
    def error(self, message):
        """A bad flag is one line and exit 1, as for the stage programs."""
        print(f"{self.prog}: error: {message} (see --help)", file=sys.stderr)
        sys.exit(1)


def parser(description):
    return _Parser(description=description, formatter_class=_Help)


def stem(path):
    """The file name without folder and extension: all a title may show of a path."""
    return os.path.splitext(os.path.basename(path))[0]


def require_file(path):
    if not os.path.isfile(path):
        raise FigureError(f"{path}: no such file")


def labelled_paths(items, default_label=None):
    """[LABEL=]PATH arguments as (label, path); an item without a label gets
    default_label(path), the file's stem by default."""
    out = []
    for item in items:
        label, _, path = item.rpartition("=")
        out.append((label or (default_label or stem)(path), path))
    return out


def write_table_csv(path, rows):
    """Rows (dicts with the same keys) as a CSV with a header; nothing when path is None."""
    if not path:
        return
    import csv

    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, list(rows[0]))
        w.writeheader()
        w.writerows(rows)


# --- stage CSVs ------------------------------------------------------------------


class Series:
    """A stage CSV: header cells 'name [unit]', read by name so extra columns are fine."""

    def __init__(self, path):
        require_file(path)
        self.path = path
        with open(path, encoding="utf-8") as f:
            header = f.readline().strip()
        if not header:
            raise FigureError(f"{path}: empty file, expected a header row")
        self.names = [cell.split(" [")[0].strip() for cell in header.split(",")]
        try:
            data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
        except ValueError as e:
            raise FigureError(f"{path}: unreadable rows ({e})") from None
        if data.shape[0] == 0:
            raise FigureError(f"{path}: no data rows")
        if data.shape[1] != len(self.names):
            raise FigureError(
                f"{path}: {data.shape[1]} values per row against {len(self.names)} header cells"
            )
        self.data = data

    def has(self, name):
        return name in self.names

    def __getitem__(self, name):
        if name not in self.names:
            raise FigureError(f"{self.path}: no column '{name}'")
        return self.data[:, self.names.index(name)]

    def require(self, *names):
        for n in names:
            self[n]

    def pressure_start_row(self):
        """gouge-inject's CSV: the row where the pressure steps start, the relaxation's last
        row (column 'relaxing'), or 0 when the CSV has no relaxation."""
        if not self.has("relaxing") or not self["relaxing"].any():
            return 0
        return int(np.nonzero(self["relaxing"])[0][-1])


# --- checkpoints -----------------------------------------------------------------


def _text(value):
    return value.decode() if isinstance(value, bytes) else str(value)


def root_attributes(path, stage=None):
    """A checkpoint's root attributes as Python values (texts decoded); with `stage`, the
    file must be that stage's."""
    import h5py

    require_file(path)
    try:
        with h5py.File(path, "r") as f:
            a = {k: (v.item() if hasattr(v, "item") else v) for k, v in f.attrs.items()}
    except OSError:
        raise FigureError(f"{path}: not an HDF5 file") from None
    a = {k: _text(v) if isinstance(v, bytes) else v for k, v in a.items()}
    if stage is not None and a.get("stage") != stage:
        raise FigureError(
            f"{path}: root attribute 'stage' is '{a.get('stage', '')}', expected '{stage}'"
        )
    return a


def run_config(path, toml_text, overrides):
    """The config a run used, as a dict: its root attributes config_toml with
    config_overrides ("section.key=value" lines, as --set takes them) applied."""
    try:
        cfg = tomllib.loads(toml_text)
    except tomllib.TOMLDecodeError as e:
        raise FigureError(f"{path}: root attribute 'config_toml' is not TOML ({e})") from None
    for line in overrides.splitlines():
        if "=" not in line:
            continue
        key, value = line.split("=", 1)
        section, _, name = key.strip().partition(".")
        try:
            cfg.setdefault(section, {})[name] = tomllib.loads(f"v = {value}")["v"]
        except tomllib.TOMLDecodeError:
            cfg.setdefault(section, {})[name] = value.strip()
    return cfg


class Checkpoint:
    """The parts of a gouge checkpoint the figures use (SI units, particle order of the file)."""

    def __init__(self, path, stage=None):
        import h5py

        require_file(path)
        self.path = path
        self.name = stem(path)
        try:
            f = h5py.File(path, "r")
        except OSError:
            raise FigureError(f"{path}: not an HDF5 file") from None
        with f:
            a = f.attrs
            for key in ("stage", "time", "config_toml"):
                if key not in a:
                    raise FigureError(f"{path}: no root attribute '{key}' (not a gouge checkpoint)")
            self.stage = _text(a["stage"])
            if stage is not None and self.stage != stage:
                raise FigureError(
                    f"{path}: root attribute 'stage' is '{self.stage}', expected '{stage}'"
                )
            self.time = float(a["time"])
            self.snapshot = _text(a["snapshot"]) if "snapshot" in a else ""
            self.imposed_pressure = float(a["imposed_pressure"]) if "imposed_pressure" in a else None
            self.config = self._config(
                _text(a["config_toml"]), _text(a["config_overrides"]) if "config_overrides" in a else ""
            )

            def read(name):
                if name not in f:
                    raise FigureError(f"{path}: no dataset '/{name}'")
                return f[name][()]

            self.position = read("particles/position")
            self.radius = read("particles/radius")
            self.group = read("particles/group")
            self.id = read("particles/id")
            self.rotation = read("particles/rotation")
            self.cell = read("cell/size")
            self.plate_y = read("plates/position")[:, 1]  # bottom, top: the faces touching the layer
            pairs = read("contacts/pairs")
            self.normal_force = read("contacts/normal_force")
            self.shear_force = read("contacts/shear_force")
        index = {int(i): k for k, i in enumerate(self.id)}
        # Contacts with a plate (column 1 negative) keep j = -1.
        try:
            self.ci = np.array([index[int(i)] for i in pairs[:, 0]], dtype=int)
            self.cj = np.array([index[int(j)] if j >= 0 else -1 for j in pairs[:, 1]], dtype=int)
        except KeyError as e:
            raise FigureError(f"{path}: /contacts/pairs names unknown particle id {e}") from None

    def _config(self, toml_text, overrides):
        return run_config(self.path, toml_text, overrides)

    def setting(self, section, key, default):
        return self.config.get(section, {}).get(key, default)

    def free(self):
        return self.group == 0

    def branches(self):
        """Particle-particle contacts: (index, from, to) with to = from + the shortest
        periodic branch, as gouge-post's contact_branch."""
        k = np.nonzero(self.cj >= 0)[0]
        xi = self.position[self.ci[k]]
        d = self.position[self.cj[k]] - xi
        for axis in (0, 2):  # periodic in x and z
            d[:, axis] -= self.cell[axis] * np.rint(d[:, axis] / self.cell[axis])
        return k, xi, xi + d

    def label(self, reference_time=None):
        """'<stem>' and 'P = .. kPa, t = .. ms' (t since reference_time when given)."""
        parts = []
        if self.imposed_pressure is not None:
            parts.append(f"P = {self.imposed_pressure / 1e3:.0f} kPa")
        if reference_time is not None:
            parts.append(f"t = {(self.time - reference_time) * 1e3:.3f} ms")
        return self.name + ("\n" + ", ".join(parts) if parts else "")


# --- output ----------------------------------------------------------------------


def output_path(out_dir, name):
    if os.path.exists(out_dir) and not os.path.isdir(out_dir):
        raise FigureError(f"{out_dir}: --out must be a folder")
    return os.path.join(out_dir, name)


def save(fig, path, quiet=False, dpi=DPI):
    """Writes the figure through a temporary file and a rename (never half a PNG)."""
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    tmp = path + ".tmp.png"
    fig.savefig(tmp, dpi=dpi)
    plt.close(fig)
    os.replace(tmp, path)
    if not quiet:
        print(f"{os.path.basename(sys.argv[0])}: wrote {path}")
