"""The agent contract: AgentConfig's shared fields, typed subclasses, one registration path,
and the report settings in their own group."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import pytest

from pushpath.config import (
    AgentConfig,
    ConfigError,
    NACConfig,
    ReinforceConfig,
    compose_config,
    doc_of,
    load_config,
    param,
)
from pushpath.config.agent import AGENT_SCHEMAS, register_agent_schema, unregister_agent_schema
from pushpath.config.store import schema_entries

SHARED = [f.name for f in dataclasses.fields(AgentConfig)]


@pytest.mark.parametrize(("agent", "schema"), [("reinforce", ReinforceConfig), ("nac", NACConfig)])
def test_each_agent_composes_to_its_typed_subclass_with_the_shared_docs(agent, schema):
    cfg = load_config([f"agent={agent}"])
    assert type(cfg.agent) is schema and isinstance(cfg.agent, AgentConfig)
    assert all(doc_of(schema, key) == doc_of(AgentConfig, key) for key in SHARED if key != "name")


def test_every_field_of_the_agent_configs_has_a_one_line_doc():
    for schema in (AgentConfig, ReinforceConfig, NACConfig):
        for f in dataclasses.fields(schema):
            doc = f.metadata.get("doc", "")
            assert doc and "\n" not in doc, f"{schema.__name__}.{f.name}"


def test_the_agent_schemas_reach_hydra_only_from_the_agent_table():
    agent_entries = {name: node for group, name, node in schema_entries() if group == "agent"}
    assert agent_entries == {f"{n}_schema": s for n, s in AGENT_SCHEMAS.items()}
    assert {"reinforce", "nac"} <= set(AGENT_SCHEMAS)


@dataclass
class NotAnAgent:
    """Has an agent's fields but not the contract."""

    name: str = param("agent", default="loose")


def test_a_schema_outside_the_contract_or_a_taken_name_is_refused():
    with pytest.raises(ConfigError, match="must subclass pushpath.config.agent.AgentConfig"):
        register_agent_schema("loose", NotAnAgent)
    with pytest.raises(ConfigError, match="'nac' already has the schema NACConfig"):
        register_agent_schema("nac", ReinforceConfig)
    register_agent_schema("nac", NACConfig)  # the same schema again: idempotent
    assert AGENT_SCHEMAS["nac"] is NACConfig and "loose" not in AGENT_SCHEMAS
    unregister_agent_schema("never-registered")  # no error


def test_report_settings_are_their_own_group_and_left_the_agent():
    cfg = load_config(["report.curve_window=7", "report.sensitivity_rate_factors=[2]"])
    assert (cfg.report.curve_window, cfg.report.sensitivity_rate_factors) == (7, [2.0])
    for old in ("agent.curve_window=7", "agent.sensitivity_batch_sizes=[3]"):
        with pytest.raises(ConfigError, match="curve_window|sensitivity_batch_sizes"):
            compose_config(["agent=nac", old])


def test_a_report_value_out_of_range_names_the_key():
    with pytest.raises(ConfigError, match="report.curve_window=0 is out of range"):
        load_config(["report.curve_window=0"])
