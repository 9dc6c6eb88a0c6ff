"""What the committed results say: the published-number check (check_published) with the paper's
qualitative claims (claims), θ_min from a sweep (onset) and the sensitivity verdicts; the summary
printed by make figures; the figures of a campaign so far."""
