"""Loading cases from files and dicts: the same keys and the same file:line:key errors as the CLI."""

from pathlib import Path

import pytest
import talus
from conftest import SOURCE, case_path, run_cli

BAD = sorted((SOURCE / "cases" / "bad").glob("*.toml"))


@pytest.mark.parametrize("path", BAD, ids=[p.stem for p in BAD])
def test_bad_case_raises_the_message_the_cli_prints(path: Path):
    cli = run_cli("check", str(path))
    assert cli.returncode == 2
    expected = cli.stderr.removeprefix("talus: bad input: ").removesuffix("\n")
    with pytest.raises(talus.InputError) as err:
        talus.load_case(path)
    assert str(err.value) == expected
    assert err.value.file == str(path)
    assert isinstance(err.value, ValueError) and isinstance(err.value, talus.TalusError)
    if err.value.line > 0:
        assert f"{path}:{err.value.line}: " in expected
    if err.value.key:
        assert f"key '{err.value.key}'" in expected


def test_error_carries_file_line_and_key():
    with pytest.raises(talus.InputError) as err:
        talus.load_case(SOURCE / "cases" / "bad" / "friction_90.toml")
    assert (err.value.line, err.value.key) == (12, "joint_set[0].friction_angle")


def test_dict_case_reads_like_the_file():
    from_file = talus.load_case(case_path("slope_planar.toml"))
    from_dict = talus.load_case(from_file.to_dict())
    assert from_dict.to_dict() == from_file.to_dict()
    assert (from_dict.name, from_dict.seed, from_dict.stages) == ("slope_planar", 3, ["cut", "mechanics"])
    assert from_dict.file == "<dict>"


def test_dict_errors_name_the_key():
    bad = {"case": {"stages": ["mechanics"]}, "joint": {"friction_angle": 95.0}}
    with pytest.raises(talus.InputError) as err:
        talus.load_case(bad)
    assert err.value.key == "joint.friction_angle"
    assert (err.value.file, err.value.line) == ("<dict>", 0)
    assert str(err.value) == "<dict>: key 'joint.friction_angle': expected a number in [0, 90), got 95"
    with pytest.raises(talus.InputError) as err:
        talus.load_case({"case": {"stages": ["cut"]}, "domian": {}})
    assert err.value.key == "domian"
    with pytest.raises(talus.InputError) as err:
        talus.load_case({"seed": None})
    assert err.value.key == "seed" and "None" in str(err.value)


def test_numpy_values_are_accepted_in_dicts():
    np = pytest.importorskip("numpy")
    c = talus.load_case({"case": {"stages": ["cut"]}, "domain": {"min": np.zeros(3), "max": np.full(3, 2.0)},
                         "seed": np.int64(5)})
    assert c.to_dict()["domain"]["max"] == [2.0, 2.0, 2.0] and c.seed == 5


def test_overrides_as_list_or_dict_match_the_cli_set():
    base = case_path("slope_planar.toml")
    listed = talus.load_case(base, ["joint.friction_angle=30", "mechanics.max_steps=10"])
    mapped = talus.load_case(base, {"joint.friction_angle": 30, "mechanics.max_steps": 10})
    again = talus.load_case(base).with_overrides({"joint.friction_angle": 30.0, "mechanics.max_steps": 10})
    assert listed.to_dict()["joint"]["friction_angle"] == 30
    assert mapped.to_dict() == listed.to_dict()
    assert again.to_dict()["joint"]["friction_angle"] == 30.0
    with pytest.raises(talus.InputError) as err:
        talus.load_case(base, {"joint.friction_angle": 95})
    cli = run_cli("check", base, "--set", "joint.friction_angle=95")
    assert str(err.value) == cli.stderr.removeprefix("talus: bad input: ").removesuffix("\n")
    assert err.value.file == "--set" and err.value.key == "joint.friction_angle"
    with pytest.raises(talus.InputError):
        talus.load_case(base, "joint.friction_angle=30")  # one string, not a list


def test_missing_file_is_bad_input():
    with pytest.raises(talus.InputError) as err:
        talus.load_case("/nonexistent/case.toml")
    assert "cannot open the case file" in str(err.value)
