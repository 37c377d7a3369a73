"""The built-in learners, registered through the ``sparsecoord`` entry-point group like any
third-party plugin: the paper's DDL and DDL-NI and its competitors."""

from sparsecoord import hookimpl

from sparsecoord_learners.baselines import IQL, JSQ
from sparsecoord_learners.cq import CQ
from sparsecoord_learners.ddl import DDL, DDLNI
from sparsecoord_learners.mtga import MTGA


@hookimpl
def register_learners(register):
    for learner in (DDL, DDLNI, CQ, MTGA, IQL, JSQ):
        register(learner)
