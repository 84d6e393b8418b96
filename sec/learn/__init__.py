"""Learning the action ontology from play (issue 28; docs/learning.md).

``traces`` reads play traces and cuts them into action instances (hand contact on -> off);
``templates`` names and groups the instances with the SEC matcher and learns each group's
SEC template from what was observed; ``conditions`` learns preconditions (SAM-style: only
what held before every successful instance) and effects, and checks the failed attempts
against them; ``model`` writes the learned actions as a complete ontology; ``compare``
lists, cell by cell, where a learned ontology differs from the shipped one and from the
thesis's Table 3.3.
"""
