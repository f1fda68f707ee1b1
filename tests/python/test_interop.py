"""Interchange: bulk episodes, Minari / D4RL / robomimic / NPZ / CSV import and
export (liblfd_interop), their round trips, files written by h5py and numpy in
each project's own layout, and every malformed-input case.

h5py and numpy are required: without them these tests fail (no skip)."""

import json
import os
import shutil
import unittest

import h5py  # noqa: F401  (python3-h5py: a missing dependency fails the module)
import numpy as np

from _common import lfd, run_cli, CLI, CliTestCase

F32 = np.float32


def write_file(path, data):
    with open(path, "wb" if isinstance(data, bytes) else "w") as f:
        f.write(data)


def read_bytes(path):
    with open(path, "rb") as f:
        return f.read()


def make_dataset(discrete=False, episodes=5, seed=0):
    """A dataset using everything a dataset can hold: two levels, every end
    flag, fields, bounds, env spec and metadata; awkward float values."""
    rng = np.random.default_rng(seed)
    if discrete:
        ds = lfd.Dataset.create_discrete(4, 3)
    else:
        ds = lfd.Dataset(4, 2)
        ds.set_action_bounds([-1.0, -2.0], [1.0, float("inf")])
    ds.set_observation_bounds([-np.inf, -1, -1, -5], [np.inf, 1, 1, 5])
    ds.set_field("pos", 0, 2)
    ds.set_field("goal", 2, 2)
    ds.env_spec = "builtin:point_reach"
    ds.set_metadata("task", "a, \"quoted\" task\nwith a newline")
    ds.set_metadata("seed", "7")
    flags = [lfd.END_TERMINATED | lfd.END_SUCCESS, lfd.END_TRUNCATED, 0,
             lfd.END_TERMINATED, lfd.END_TRUNCATED | lfd.END_SIM_FAILURE]
    for e in range(episodes):
        n = 3 + e
        obs = rng.standard_normal((n + 1, 4)).astype(F32) * F32(1e-7 if e == 1 else 1.0)
        obs[0, 0] = F32(1.0) / F32(3.0)  # needs all 9 digits
        if discrete:
            act = rng.integers(0, 3, size=(n, 1)).astype(F32)
        else:
            act = rng.uniform(-1, 1, size=(n, 2)).astype(F32)
        rew = rng.standard_normal(n).astype(F32)
        ds.add_episode(obs, act, rew, end_flags=flags[e % len(flags)], quality_level=e % 2)
    return ds


def snapshot(ds):
    """Everything observable about a dataset, floats as raw bytes."""
    info = ds.info()
    eps = []
    for i in range(info.episodes):
        ei = ds.episode_info(i)
        o, a, r = ds.episode(i)
        eps.append((ei.quality_level, ei.end_flags, ei.steps, np.asarray(o, F32).tobytes(),
                    np.asarray(a, F32).tobytes(), np.asarray(r, F32).tobytes()))
    bounds = None if ds.discrete else tuple(np.asarray(b, F32).tobytes()
                                            for b in ds.action_bounds())
    return dict(obs_dim=info.obs_dim, act_dim=info.act_dim, kind=info.action_kind,
                n=info.n_actions, episodes=eps, fields=ds.fields(), metadata=ds.metadata(),
                env=ds.env_spec, act_bounds=bounds,
                obs_bounds=tuple(np.asarray(b, F32).tobytes() for b in ds.observation_bounds()))


class Tmp(CliTestCase):
    """A temporary folder (CliTestCase's) and a refusal assertion."""

    def assertRefused(self, status, fn, *needles):
        with self.assertRaises(lfd.LFDError) as cm:
            fn()
        self.assertEqual(cm.exception.status, status, cm.exception.message)
        for n in needles:
            self.assertIn(n, cm.exception.message)
        return cm.exception.message


class BulkEpisodeTest(Tmp):
    def test_add_episode_equals_step_by_step(self):
        rng = np.random.default_rng(1)
        obs = rng.standard_normal((11, 3)).astype(F32)
        act = rng.standard_normal((10, 2)).astype(F32)
        rew = rng.standard_normal(10).astype(F32)
        a = lfd.Dataset(3, 2)
        a.add_episode(obs, act, rew, end_flags=lfd.END_SUCCESS, quality_level=2)
        b = lfd.Dataset(3, 2)
        b.begin_episode(2)
        for t in range(10):
            b.add_step(obs[t], act[t], rew[t])
        b.end_episode(obs[10], lfd.END_SUCCESS)
        self.assertEqual(snapshot(a), snapshot(b))
        # The final observation given apart, and rewards left out (zeros).
        c = lfd.Dataset(3, 2)
        c.add_episode(obs[:10], act, None, final_obs=obs[10])
        o, _, r = c.episode(0)
        self.assertTrue(np.array_equal(o, obs))
        self.assertTrue(np.array_equal(r, np.zeros(10, F32)))

    def test_bad_episodes_are_refused_and_change_nothing(self):
        ds = lfd.Dataset(3, 1)
        ds.add_episode(np.zeros((3, 3)), np.zeros((2, 1)))
        obs = np.zeros((6, 3), F32)
        obs[4, 2] = np.nan
        self.assertRefused(lfd.E_NUMERIC, lambda: ds.add_episode(obs, np.zeros((5, 1))),
                           "step 4", "value 2")
        self.assertRefused(lfd.E_DIMENSION, lambda: ds.add_episode(np.zeros((5, 3)),
                                                                   np.zeros((5, 1))))
        self.assertRefused(lfd.E_INVALID_ARGUMENT,
                           lambda: ds.add_episode(np.zeros((2, 3)), np.zeros((1, 1)),
                                                  end_flags=0x4000))
        ds.begin_episode(0)
        self.assertRefused(lfd.E_STATE, lambda: ds.add_episode(np.zeros((2, 3)),
                                                               np.zeros((1, 1))), "open")
        ds.discard_episode()
        self.assertEqual(ds.info().episodes, 1)
        self.assertEqual(ds.info().steps, 2)
        d = lfd.Dataset.create_discrete(2, 3)
        self.assertRefused(lfd.E_INVALID_ARGUMENT,
                           lambda: d.add_episode(np.zeros((3, 2)), np.array([[0], [3]])))


class RoundTripTest(Tmp):
    def check_round_trip(self, fmt, discrete):
        ds = make_dataset(discrete)
        out = self.path("out." + fmt if fmt != "minari" else "out_minari")
        ds.to_file(out, fmt)
        back = lfd.Dataset.from_file(out)  # auto detection
        self.assertEqual(snapshot(back), snapshot(ds))
        back2 = lfd.Dataset.from_file(out, format=fmt)
        self.assertEqual(snapshot(back2), snapshot(ds))
        leftovers = [n for n in os.listdir(self.dir) if ".tmp." in n]
        self.assertEqual(leftovers, [])

    def test_every_format_round_trips_bit_for_bit(self):
        for fmt in ("minari", "d4rl", "npz", "csv"):
            for discrete in (False, True):
                with self.subTest(fmt=fmt, discrete=discrete):
                    self.check_round_trip(fmt, discrete)
                    for n in os.listdir(self.dir):
                        p = self.path(n)
                        shutil.rmtree(p) if os.path.isdir(p) else os.remove(p)

    def test_export_is_readable_by_the_formats_own_tools(self):
        ds = make_dataset()
        ds.to_file(self.path("m"), "minari")
        with h5py.File(self.path("m/data/main_data.hdf5"), "r") as f:
            ep = f["episode_2"]
            self.assertEqual(ep["observations"].shape, (6, 4))
            self.assertEqual(ep["actions"].shape, (5, 2))
            self.assertEqual(ep["terminations"].dtype, np.bool_)
            self.assertEqual(int(f.attrs["total_episodes"]), 5)
        meta = json.loads(read_bytes(self.path("m/metadata.json")))
        self.assertEqual(meta["total_steps"], sum(3 + e for e in range(5)))
        self.assertEqual(json.loads(meta["action_space"])["type"], "Box")
        ds.to_file(self.path("d.hdf5"), "d4rl")
        with h5py.File(self.path("d.hdf5"), "r") as f:
            self.assertEqual(f["observations"].shape, (25, 4))
            self.assertEqual(int(np.sum(f["terminals"][:]) + np.sum(f["timeouts"][:])), 5)
        ds.to_file(self.path("n.npz"), "npz")
        z = np.load(self.path("n.npz"))
        self.assertEqual(z["actions"].shape, (25, 2))
        self.assertEqual(z["terminals"].dtype, np.bool_)
        o, _, _ = ds.episode(0)
        self.assertTrue(np.array_equal(z["observations"][:3], o[:3]))


class ForeignFilesTest(Tmp):
    """Files written the way each project writes them, read by lfd."""

    def test_minari_directory_with_dict_observations(self):
        root = self.path("pointmaze")
        os.makedirs(os.path.join(root, "data"))
        rng = np.random.default_rng(3)
        lengths = [4, 6, 5]
        with h5py.File(os.path.join(root, "data", "main_data.hdf5"), "w") as f:
            for i, n in enumerate(lengths):
                g = f.create_group("episode_%d" % i)
                g.attrs["id"] = i
                o = g.create_group("observations")
                o["observation"] = rng.standard_normal((n + 1, 4))  # float64 in Minari
                o["desired_goal"] = rng.standard_normal((n + 1, 2))
                o["achieved_goal"] = rng.standard_normal((n + 1, 2))
                g["actions"] = rng.uniform(-1, 1, (n, 2)).astype(F32)
                g["rewards"] = rng.standard_normal(n)
                g["terminations"] = np.array([False] * (n - 1) + [i == 0])
                g["truncations"] = np.array([False] * (n - 1) + [i != 0])
                g.create_group("infos")["success"] = np.array([False] * (n - 1) + [i == 0])
            f.attrs["total_episodes"] = 3
        space = {"type": "Box", "dtype": "float32", "shape": [2], "low": [-1.0, -1.0],
                 "high": [1.0, 1.0]}
        write_file(os.path.join(root, "metadata.json"), json.dumps(
            {"dataset_id": "pointmaze/umaze-v1", "total_episodes": 3,
             "action_space": json.dumps(space),
             "observation_space": json.dumps({"type": "Dict", "subspaces": {}})}))
        ds = lfd.Dataset.from_file(root, level=2)
        self.assertEqual((ds.obs_dim, ds.act_dim), (8, 2))
        self.assertEqual(ds.fields(), [("achieved_goal", 0, 2), ("desired_goal", 2, 2),
                                       ("observation", 4, 4)])
        self.assertEqual([ds.episode_info(i).steps for i in range(3)], lengths)
        self.assertEqual(ds.episode_info(0).end_flags, lfd.END_TERMINATED | lfd.END_SUCCESS)
        self.assertEqual(ds.episode_info(1).end_flags, lfd.END_TRUNCATED)
        self.assertEqual({ds.episode_info(i).quality_level for i in range(3)}, {2})
        lo, hi = ds.action_bounds()
        self.assertEqual(list(lo), [-1.0, -1.0])
        self.assertEqual(ds.metadata()["minari_dataset_id"], "pointmaze/umaze-v1")
        with h5py.File(os.path.join(root, "data", "main_data.hdf5"), "r") as f:
            want = np.concatenate([f["episode_1/observations/desired_goal"][:],
                                   f["episode_1/observations/observation"][:]], axis=1)
        # Keys chosen and ordered by the caller.
        ds2 = lfd.Dataset.from_file(root, obs_keys=["desired_goal", "observation"])
        o, _, _ = ds2.episode(1)
        self.assertTrue(np.array_equal(o, want.astype(F32)))
        self.assertRefused(lfd.E_FORMAT, lambda: lfd.Dataset.from_file(root, obs_keys="nope"),
                           "nope", "desired_goal")

    def test_d4rl_flat_file_with_and_without_next_observations(self):
        n = 10
        rng = np.random.default_rng(4)
        obs = rng.standard_normal((n, 3)).astype(F32)
        nxt = rng.standard_normal((n, 3)).astype(F32)
        act = rng.standard_normal((n, 2)).astype(F32)
        rew = rng.standard_normal(n).astype(F32)
        term = np.zeros(n, bool)
        term[3] = True
        tout = np.zeros(n, bool)
        tout[7] = True
        for with_next in (True, False):
            p = self.path("d4rl_%d.hdf5" % with_next)
            with h5py.File(p, "w") as f:
                f["observations"], f["actions"], f["rewards"] = obs, act, rew
                f["terminals"], f["timeouts"] = term, tout
                if with_next:
                    f["next_observations"] = nxt
            ds = lfd.Dataset.from_file(p)
            steps = [ds.episode_info(i).steps for i in range(len(ds))]
            flags = [ds.episode_info(i).end_flags for i in range(len(ds))]
            if with_next:
                # Cut after rows 3 and 7; the tail 8..9 is an unfinished episode.
                self.assertEqual(steps, [4, 4, 2])
                o, a, r = ds.episode(1)
                self.assertTrue(np.array_equal(o[:4], obs[4:8]))
                self.assertTrue(np.array_equal(o[4], nxt[7]))
                self.assertTrue(np.array_equal(a, act[4:8]))
            else:
                # Each episode's last row is only its final observation.
                self.assertEqual(steps, [3, 3, 1])
                o, _, _ = ds.episode(0)
                self.assertTrue(np.array_equal(o[3], obs[3]))
            self.assertEqual(flags, [lfd.END_TERMINATED, lfd.END_TRUNCATED, lfd.END_TRUNCATED])

    def write_robomimic(self, path, demos=6, next_obs=True):
        rng = np.random.default_rng(5)
        with h5py.File(path, "w") as f:
            data = f.create_group("data")
            data.attrs["env_args"] = json.dumps({"env_name": "Lift"})
            for i in range(demos):
                n = 5 + i
                g = data.create_group("demo_%d" % i)
                g.attrs["num_samples"] = n
                for grp in ("obs", "next_obs") if next_obs else ("obs",):
                    o = g.create_group(grp)
                    o["robot0_eef_pos"] = rng.standard_normal((n, 3))
                    o["object"] = rng.standard_normal((n, 5))
                g["actions"] = rng.uniform(-1, 1, (n, 7))
                g["rewards"] = np.r_[np.zeros(n - 1), 1.0]
                g["dones"] = np.r_[np.zeros(n - 1), float(i % 2 == 0)]
                g["states"] = rng.standard_normal((n, 9))
            mask = f.create_group("mask")
            mask["better"] = np.array([b"demo_0", b"demo_3"])
            mask["okay"] = np.array([b"demo_1", b"demo_4"], dtype="S6")
            mask["worse"] = np.array([b"demo_2"])
        return path

    def test_robomimic_masks_become_levels(self):
        p = self.write_robomimic(self.path("lift.hdf5"))
        ds = lfd.Dataset.from_file(p, levels_from_mask="better,okay,worse")
        self.assertEqual(len(ds), 5)  # demo_5 is in no mask
        levels = sorted((ds.episode_info(i).quality_level, ds.episode_info(i).steps)
                        for i in range(5))
        self.assertEqual(levels, [(0, 5), (0, 8), (1, 6), (1, 9), (2, 7)])
        self.assertEqual(ds.fields(), [("object", 0, 5), ("robot0_eef_pos", 5, 3)])
        self.assertEqual(ds.episode_info(0).end_flags, lfd.END_TERMINATED | lfd.END_SUCCESS)
        self.assertEqual(ds.episode_info(1).end_flags, lfd.END_TRUNCATED)
        with h5py.File(p, "r") as f:
            want_final = np.r_[f["data/demo_0/next_obs/robot0_eef_pos"][-1],
                               f["data/demo_0/next_obs/object"][-1]].astype(F32)
        ds2 = lfd.Dataset.from_file(p, obs_keys=["robot0_eef_pos", "object"])
        self.assertEqual(len(ds2), 6)
        o, a, _ = ds2.episode(0)
        self.assertTrue(np.array_equal(o[-1], want_final))
        self.assertEqual(a.shape, (5, 7))
        self.assertIn("Lift", ds.metadata()["robomimic_env_args"])
        self.assertRefused(lfd.E_FORMAT,
                           lambda: lfd.Dataset.from_file(p, levels_from_mask="better,best"),
                           "best", "okay")
        # Without next_obs the last row is the final observation.
        p2 = self.write_robomimic(self.path("lift2.hdf5"), demos=2, next_obs=False)
        ds3 = lfd.Dataset.from_file(p2)
        self.assertEqual([ds3.episode_info(i).steps for i in range(2)], [4, 5])

    def test_numpy_savez_files(self):
        rng = np.random.default_rng(6)
        arrays = dict(observations=rng.standard_normal((8, 3)).astype(np.float64),
                      actions=rng.standard_normal((8, 1)).astype(F32),
                      rewards=rng.standard_normal(8).astype(F32),
                      terminals=np.array([0, 0, 1, 0, 0, 0, 0, 1], bool),
                      timeouts=np.zeros(8, bool),
                      next_observations=rng.standard_normal((8, 3)).astype(F32))
        for save in (np.savez, np.savez_compressed):
            p = self.path("x_%s.npz" % save.__name__)
            save(p, **arrays)
            ds = lfd.Dataset.from_file(p)
            self.assertEqual([ds.episode_info(i).steps for i in range(len(ds))], [3, 5])
            o, a, _ = ds.episode(1)
            self.assertTrue(np.array_equal(o[:5], arrays["observations"][3:].astype(F32)))
            self.assertTrue(np.array_equal(a[:, 0], arrays["actions"][3:, 0]))

    def test_hand_written_csv(self):
        p = self.path("demo.csv")
        with open(p, "w") as f:
            f.write("episode,step,level,end_flags,reward,obs_0,obs_1,act_0\n")
            f.write("0,0,1,,0.5,1,2,0.1\n0,1,1,,0.5,3,4,0.2\n0,2,1,3,,5,6,\n")
            f.write("1,0,0,,1,7,8,0.3\n1,1,0,,1,9,10,0.4\n")  # no final row
        ds = lfd.Dataset.from_file(p)
        self.assertEqual([ds.episode_info(i).steps for i in range(2)], [2, 1])
        self.assertEqual(ds.episode_info(0).quality_level, 1)
        self.assertEqual(ds.episode_info(0).end_flags, 3)
        o, a, r = ds.episode(1)
        self.assertEqual(o.tolist(), [[7, 8], [9, 10]])

    def test_several_files_form_one_ranked_dataset(self):
        paths = []
        for i, n in enumerate((2, 3, 4)):
            ds = lfd.Dataset(4, 2)
            for _ in range(n):
                ds.add_episode(np.full((3, 4), i, F32), np.zeros((2, 2)), [1, 1])
            paths.append(self.path("level%d.npz" % i))
            ds.to_file(paths[-1], "npz")
        merged = lfd.Dataset.from_file(paths)
        self.assertEqual([lv.episodes for lv in merged.levels()], [2, 3, 4])
        self.assertEqual([lv.level for lv in merged.levels()], [0, 1, 2])
        other = lfd.Dataset(5, 2)
        other.add_episode(np.zeros((2, 5)), np.zeros((1, 2)))
        other.to_file(self.path("other.csv"), "csv")
        self.assertRefused(lfd.E_DIMENSION,
                           lambda: lfd.Dataset.from_file([paths[0], self.path("other.csv")]),
                           "other.csv", "share their spaces")


class MalformedInputTest(Tmp):
    def d4rl(self, name, **override):
        n = 6
        arrays = dict(observations=np.zeros((n, 3), F32), actions=np.zeros((n, 2), F32),
                      rewards=np.zeros(n, F32), terminals=np.r_[np.zeros(n - 1), 1] > 0)
        arrays.update(override)
        p = self.path(name)
        with h5py.File(p, "w") as f:
            for k, v in arrays.items():
                if v is not None:
                    f[k] = v
        return p

    def test_hdf5_errors_name_the_file_and_the_key(self):
        p = self.d4rl("missing.hdf5", rewards=None)
        self.assertRefused(lfd.E_FORMAT, lambda: lfd.Dataset.from_file(p, format="d4rl"),
                           "missing.hdf5", "'rewards'", "missing")
        p = self.d4rl("ragged.hdf5", actions=np.zeros((5, 2), F32))
        self.assertRefused(lfd.E_FORMAT, lambda: lfd.Dataset.from_file(p), "ragged.hdf5",
                           "'actions'", "5 rows")
        obs = np.zeros((6, 3), F32)
        obs[2, 1] = np.nan
        p = self.d4rl("nan.hdf5", observations=obs)
        self.assertRefused(lfd.E_NUMERIC, lambda: lfd.Dataset.from_file(p), "nan.hdf5",
                           "step 2")
        p = self.d4rl("text.hdf5", rewards=np.array([b"a"] * 6))
        self.assertRefused(lfd.E_FORMAT, lambda: lfd.Dataset.from_file(p), "'rewards'",
                           "not numeric")
        p = self.d4rl("good.hdf5")
        data = read_bytes(p)
        for cut in (len(data) // 2, 100, 7):
            t = self.path("truncated_%d.hdf5" % cut)
            write_file(t, data[:cut])
            self.assertRefused(lfd.E_FORMAT, lambda: lfd.Dataset.from_file(t, format="d4rl"),
                               "truncated_%d.hdf5" % cut)
        junk = self.path("junk.hdf5")
        write_file(junk, b"not hdf5 at all" * 10)
        self.assertRefused(lfd.E_FORMAT, lambda: lfd.Dataset.from_file(junk), "not an HDF5")
        with h5py.File(self.path("empty.hdf5"), "w") as f:
            f["something"] = np.zeros(3)
        self.assertRefused(lfd.E_FORMAT, lambda: lfd.Dataset.from_file(self.path("empty.hdf5")),
                           "no known layout")
        self.assertRefused(lfd.E_IO, lambda: lfd.Dataset.from_file(self.path("absent.hdf5")),
                           "absent.hdf5")

    def test_npz_and_csv_errors(self):
        ds = make_dataset()
        ds.to_file(self.path("a.npz"), "npz")
        data = read_bytes(self.path("a.npz"))
        write_file(self.path("cut.npz"), data[: len(data) - 40])
        self.assertRefused(lfd.E_FORMAT, lambda: lfd.Dataset.from_file(self.path("cut.npz")),
                           "cut.npz")
        flipped = bytearray(data)
        flipped[200] ^= 0xFF
        write_file(self.path("flip.npz"), bytes(flipped))
        self.assertRefused(lfd.E_FORMAT, lambda: lfd.Dataset.from_file(self.path("flip.npz")),
                           "flip.npz")
        np.savez(self.path("nokey.npz"), observations=np.zeros((3, 2)))
        self.assertRefused(lfd.E_FORMAT, lambda: lfd.Dataset.from_file(self.path("nokey.npz")),
                           "'actions'", "missing")
        bad = self.path("bad.csv")
        write_file(bad, "episode,obs_0,act_0,reward\n0,1,x,0\n")
        self.assertRefused(lfd.E_FORMAT, lambda: lfd.Dataset.from_file(bad), "line 2", "act_0")
        write_file(bad, "episode,obs_0,act_0\n0,1,2,3\n")
        self.assertRefused(lfd.E_FORMAT, lambda: lfd.Dataset.from_file(bad), "4 cells")
        # The lfd record's whole numbers must be JSON integers in range (interop_csv_fuzz
        # found a level of 7.7e23, cast to int32: undefined behaviour, a crash in the fuzzer).
        ds.to_file(self.path("rec.csv"), "csv")
        text = read_bytes(self.path("rec.csv")).decode()
        record = text.splitlines()[0]
        self.assertTrue(record.startswith("# lfd {"), record[:40])
        for key, value in (("levels", "7.7e23"), ("levels", "0.5"), ("end_flags", "-1"),
                           ("levels", "4294967296")):
            j = json.loads(record[len("# lfd "):])
            j[key][0] = json.loads(value)
            write_file(bad, "# lfd " + json.dumps(j) + "\n" + text.split("\n", 1)[1])
            self.assertRefused(lfd.E_FORMAT, lambda: lfd.Dataset.from_file(bad), key,
                               "whole number")

    def test_special_files_are_refused_without_blocking(self):
        fifo = self.path("pipe.csv")
        os.mkfifo(fifo)  # no writer: opening it for reading would block forever
        self.assertRefused(lfd.E_IO, lambda: lfd.Dataset.from_file(fifo), "pipe.csv",
                           "not a regular file")
        self.assertRefused(lfd.E_IO, lambda: lfd.Dataset.from_file(fifo, format="npz"),
                           "not a regular file")
        ds = make_dataset()
        self.assertRefused(lfd.E_IO, lambda: ds.to_file(fifo, "csv"), "not a regular file")
        self.assertTrue(os.path.exists(fifo))  # left as it was
        root = self.path("mds")
        ds.to_file(root, "minari")
        os.remove(os.path.join(root, "metadata.json"))
        os.mkfifo(os.path.join(root, "metadata.json"))
        self.assertRefused(lfd.E_IO, lambda: lfd.Dataset.from_file(root), "metadata.json")

    def test_nothing_half_written(self):
        ds = make_dataset()
        self.assertRefused(lfd.E_IO, lambda: ds.to_file(self.path("no/such/dir/x.npz"), "npz"),
                           "does not exist")
        target = self.path("m")
        os.makedirs(target)
        write_file(os.path.join(target, "keep.txt"), "mine")
        self.assertRefused(lfd.E_IO, lambda: ds.to_file(target, "minari"), "not an empty")
        self.assertEqual(os.listdir(target), ["keep.txt"])
        self.assertRefused(lfd.E_UNSUPPORTED, lambda: ds.to_file(self.path("r.hdf5"),
                                                                 "robomimic"))
        self.assertRefused(lfd.E_INVALID_ARGUMENT, lambda: lfd.Dataset(2, 1).to_file(
            self.path("e.csv"), "csv"), "no complete episode")
        # A failed export leaves an existing file as it was.
        p = self.path("keep.csv")
        ds.to_file(p, "csv")
        before = read_bytes(p)
        os.chmod(self.dir, 0o500)
        try:
            if os.access(self.dir, os.W_OK):  # root ignores the mode
                return
            self.assertRefused(lfd.E_IO, lambda: make_dataset(seed=9).to_file(p, "csv"))
        finally:
            os.chmod(self.dir, 0o700)
        self.assertEqual(read_bytes(p), before)
        self.assertEqual([n for n in os.listdir(self.dir) if ".tmp." in n], [])


class CliTest(Tmp):
    def test_import_and_export_commands(self):
        self.assertIsNotNone(CLI, "the lfd executable was not found")
        ds = make_dataset()
        ds.save(self.path("d.lfdd"))
        r = run_cli("demos", "export", self.path("d.lfdd"), "--format", "d4rl", "-o",
                    self.path("d.hdf5"))
        self.assertEqual(r.returncode, 0, r.stderr)
        r = run_cli("demos", "export", self.path("d.lfdd"), "--format", "minari", "-o",
                    self.path("mds"))
        self.assertEqual(r.returncode, 0, r.stderr)
        r = run_cli("demos", "import", self.path("d.hdf5"), self.path("mds"), "-o",
                    self.path("both.lfdd"))
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("imported 2 files: 10 episodes", r.stdout)
        both = lfd.Dataset.load(self.path("both.lfdd"))
        self.assertEqual([lv.episodes for lv in both.levels()], [5, 5])
        r = run_cli("demos", "import", self.path("d.lfdd"), "-o", self.path("x.lfdd"))
        self.assertEqual(r.returncode, 1)
        self.assertIn("LFD_E_FORMAT", r.stderr)
        self.assertIn("d.lfdd", r.stderr)
        self.assertFalse(os.path.exists(self.path("x.lfdd")))


if __name__ == "__main__":
    unittest.main()
