"""UFF 58 / 58b: round trips with pyuff, files other programs wrote, and bad input."""


import numpy as np
import pytest
import pyuff

from boringbar.errors import InputError
from boringbar.io.uff import (
    coherence_functions,
    frf_functions,
    read_time,
    read_time_records,
    read_uff,
    time_functions,
    write_uff,
)
from boringbar.types import FRF, Dof, TimeData

@pytest.fixture
def peer(peer_data):
    def path(name):
        full = peer_data / "pyuff" / name
        assert full.exists(), f"peer file {full} missing"
        return full
    return path


@pytest.fixture
def time_data(rng):
    return TimeData(rng.standard_normal((3, 1001)), 1 / 10240, (Dof(6, -2), Dof(6, -1), Dof(3, 2)),
                    ("force", "force", "acceleration"))


@pytest.mark.parametrize("binary", [True, False])
def test_time_round_trip_through_pyuff(tmp_path, time_data, binary):
    path = tmp_path / "t.uff"
    write_uff(path, time_functions(time_data), binary=binary)
    sets = pyuff.UFF(str(path)).read_sets()
    tol = 0 if binary else 1e-12  # ASCII E20.12 keeps 13 digits
    for k, s in enumerate(sets):
        assert (s["func_type"], s["rsp_node"], s["rsp_dir"]) == (1, time_data.dofs[k].node, time_data.dofs[k].direction)
        assert s["ordinate_spec_data_type"] == (13 if k < 2 else 12)
        assert s["abscissa_inc"] == pytest.approx(1 / 10240, rel=1e-12)
        np.testing.assert_allclose(s["data"], time_data.data[k], rtol=tol, atol=tol * 5)
    back = read_time(path).load()
    assert back.dofs == time_data.dofs and back.quantities == time_data.quantities
    assert back.dt == 1 / 10240
    np.testing.assert_allclose(back.data, time_data.data, rtol=tol, atol=tol * 5)


@pytest.mark.parametrize("binary", [True, False])
def test_frf_and_coherence_round_trip_through_pyuff(tmp_path, rng, binary):
    f = np.arange(0, 100.5, 0.5)
    h = rng.standard_normal((f.size, 2, 2)) + 1j * rng.standard_normal((f.size, 2, 2))
    frf = FRF(f, h, (Dof(1, 3), Dof(2, -2)), (Dof(6, -2), Dof(6, -1)), "accelerance")
    coh = rng.uniform(0.5, 1, (f.size, 2))
    path = tmp_path / "f.uff"
    write_uff(path, frf_functions(frf) + coherence_functions(f, coh, frf.responses), binary=binary)
    sets = pyuff.UFF(str(path)).read_sets()
    tol = 0 if binary else 1e-12
    for k, s in enumerate(sets[:4]):
        p, q = divmod(k, 2)
        assert (s["func_type"], s["rsp_dir"], s["ref_node"], s["ref_dir"]) == (4, frf.responses[p].direction, 6,
                                                                                 frf.references[q].direction)
        assert (s["ordinate_spec_data_type"], s["orddenom_spec_data_type"]) == (12, 13)
        np.testing.assert_allclose(s["data"], h[:, p, q], rtol=tol, atol=tol * 5)
    assert [s["func_type"] for s in sets[4:]] == [26, 26]
    ours = read_uff(path)
    np.testing.assert_allclose(ours[1].values, h[:, 0, 1], rtol=tol, atol=tol * 5)
    np.testing.assert_allclose(ours[5].values, coh[:, 1], rtol=tol, atol=tol * 5)
    assert ours[0].x[-1] == 100.0


@pytest.mark.parametrize("binary", [0, 1])
def test_reads_what_pyuff_writes(tmp_path, time_data, binary):
    path = tmp_path / "p.uff"
    u = pyuff.UFF(str(path))
    n = time_data.n_samples
    sets = [pyuff.prepare_58(
        binary=binary, id1="pyuff", id2="NONE", id3="NONE", id4="NONE", id5="NONE", func_type=1, ver_num=0,
        load_case_id=0, rsp_ent_name="NONE", rsp_node=k + 1, rsp_dir=-2, ref_ent_name="NONE", ref_node=0, ref_dir=0,
        ord_data_type=4, num_pts=n, abscissa_spacing=1, abscissa_min=0.0, abscissa_inc=1 / 10240, z_axis_value=0.0,
        abscissa_spec_data_type=17, abscissa_len_unit_exp=0, abscissa_force_unit_exp=0, abscissa_temp_unit_exp=0,
        abscissa_axis_units_lab="s", ordinate_spec_data_type=12, ordinate_len_unit_exp=0, ordinate_force_unit_exp=0,
        ordinate_temp_unit_exp=0, ordinate_axis_units_lab="m/s2", orddenom_spec_data_type=0,
        orddenom_len_unit_exp=0, orddenom_force_unit_exp=0, orddenom_temp_unit_exp=0, orddenom_axis_units_lab="NONE",
        z_axis_spec_data_type=0, z_axis_len_unit_exp=0, z_axis_force_unit_exp=0, z_axis_temp_unit_exp=0,
        z_axis_axis_units_lab="NONE", data=time_data.data[k], x=np.arange(n) / 10240) for k in range(3)]
    u.write_sets(sets, mode="add")
    back = read_time(path).load()
    assert back.dofs == (Dof(1, -2), Dof(2, -2), Dof(3, -2))
    # pyuff writes the increment as 9.76563E-05; the reader restores 1/10240
    assert back.dt == 1 / 10240
    tol = 0 if binary else 5e-12
    np.testing.assert_allclose(back.data, time_data.data, rtol=tol, atol=tol)


def test_peer_ascii_and_binary_58_are_the_same_signal(peer):
    ascii_ = read_time(peer("Sample_UFF58_ascii.uff")).load()
    binary = read_time(peer("Sample_UFF58b_bin.uff")).load()
    assert ascii_.n_samples == binary.n_samples == 79292
    assert ascii_.quantities == ("sound pressure",)
    assert 1 / ascii_.dt == pytest.approx(65536)
    np.testing.assert_allclose(ascii_.data, binary.data, rtol=5e-6, atol=1e-8)  # ASCII keeps 6 digits
    # pyuff agrees on the binary file
    s = pyuff.UFF(str(peer("Sample_UFF58b_bin.uff"))).read_sets(0)
    np.testing.assert_array_equal(binary.data[0], s["data"])


def test_peer_binary_file_pyuff_once_could_not_read(peer):
    src = read_time(peer("MPSTD#Set001_2024_10_08_10_27_07.uff"))
    assert len(src.dofs) == 4 and src.n_samples == 222400 and 1 / src.dt == pytest.approx(3200)
    assert src.dofs[0] == Dof(1, 3) and src.quantities == ("acceleration",) * 4
    part = src.read(1000, 1010)
    np.testing.assert_array_equal(part, src.load().data[:, 1000:1010])
    sets = pyuff.UFF(str(peer("MPSTD#Set001_2024_10_08_10_27_07.uff"))).read_sets()
    np.testing.assert_array_equal(src.load().data[2], sets[2]["data"])


@pytest.mark.parametrize("name, n, first", [
    ("binary8byte.uff", 250, 0.0),
    ("time-history-not-all-columns-filled.uff", 13, -3.81956),
    ("non_ascii_header.uff", 6, 0.407994),
])
def test_unusual_but_legal_peer_files(peer, name, n, first):
    funcs = read_uff(peer(name))
    assert len(funcs) == 1 and funcs[0].n_points == n
    assert funcs[0].values[0] == pytest.approx(first)


def test_units_label_in_latin1_is_kept(peer):
    funcs = read_uff(peer("non_ascii_header.uff"))
    assert "²" in funcs[0].ordinate.units


def test_truncated_record_warns_and_reads_what_is_there(peer):
    with pytest.warns(UserWarning, match="declares 2508876 points but holds 42"):
        funcs = read_uff(peer("dataset_milestone_in_header.uff"))
    assert funcs[0].n_points == 42 and funcs[0].reference == Dof(0, 0)


def test_geometry_only_files_have_no_time_records(peer):
    assert read_uff(peer("TestLab 161 164 18 15 82.uff")) == []
    with pytest.raises(InputError, match="no time records"):
        read_time(peer("mesh_Oros-modal_uff15_uff2412.uff"))


def test_repeated_dof_sets_are_separate_records(tmp_path, rng):
    hits = [TimeData(rng.standard_normal((2, 64)), 1e-3, (Dof(1, 3), Dof(2, 3)), ("force", "acceleration"))
            for _ in range(3)]
    path = tmp_path / "hits.uff"
    write_uff(path, [f for h in hits for f in time_functions(h)])
    records = read_time_records(path)
    assert len(records) == 3
    np.testing.assert_array_equal(records[2].load().data, hits[2].data)


def test_existing_file_is_not_overwritten(tmp_path, time_data):
    path = tmp_path / "keep.uff"
    path.write_text("precious")
    with pytest.raises(InputError, match="exists; refusing to overwrite"):
        write_uff(path, time_functions(time_data))
    assert path.read_text() == "precious"
    write_uff(path, time_functions(time_data), overwrite=True)
    assert read_time(path).n_samples == 1001
    assert [p.name for p in tmp_path.iterdir()] == ["keep.uff"]  # no temporary left behind


def test_nan_is_refused_not_written_as_zero(tmp_path, time_data):
    bad = TimeData(np.where(np.arange(1001) == 5, np.nan, time_data.data), time_data.dt, time_data.dofs,
                   time_data.quantities)
    with pytest.raises(InputError, match="NaN or infinite"):
        write_uff(tmp_path / "nan.uff", time_functions(bad))
    assert not list(tmp_path.iterdir())


def test_malformed_files_are_named(tmp_path):
    path = tmp_path / "bad.uff"
    path.write_text("    -1\n    58\nid\nid\nid\nid\nid\n    1   garbage\n")
    with pytest.raises(InputError, match=r"bad.uff: record 1 \(dataset 58 at byte 7\): .*(record 6|header lines)"):
        read_uff(path)
    with pytest.raises(InputError, match="cannot read"):
        read_uff(tmp_path / "missing.uff")
