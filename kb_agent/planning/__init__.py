"""Planning over the KnowledgeBase with unified-planning (the only UP importer, lazily)."""

from kb_agent.planning.engines import java_problem
from kb_agent.planning.planner import PlanCache, Planner
from kb_agent.planning.result import PlanResult, PlanStatus, PlanStep

__all__ = ["PlanCache", "PlanResult", "PlanStatus", "PlanStep", "Planner", "java_problem"]
