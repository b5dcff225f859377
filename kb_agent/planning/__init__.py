"""Planning over the KnowledgeBase with unified-planning (the only UP importer, lazily)."""

from kb_agent.planning.planner import PlanCache, Planner, PlanResult, PlanStatus, PlanStep, java_problem

__all__ = ["PlanCache", "PlanResult", "PlanStatus", "PlanStep", "Planner", "java_problem"]
