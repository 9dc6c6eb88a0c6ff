"""A preset's simulations in resumable segments (make campaign, campaign-status, campaign-commit,
campaign-estimate): `python3 -m pipeline.campaign run|status|commit|segment`; `__main__` says how."""
