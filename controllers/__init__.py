"""Ready controllers for arena, one module per algorithm; installed as ``arena.controllers``.

Name one in a scenario by its short name (``controller: bug2``, ``games:SumoCharger`` for a
module holding several; ``arena list controllers`` shows them all) or as
``"arena.controllers.<module>:<Class>"``.
"""
