"""Control laws (thesis chapters 6-7): Kanayama backstepping (:mod:`.backstepping`), sliding mode
(:mod:`.sliding_mode`), the CMAC feed-forward (:mod:`.cmac`), resolved-rate redundancy resolution
(:mod:`.resolved_rate`), joint-space PD (:mod:`.joint_pd`) and open-loop torques (:mod:`.open_loop`)."""
