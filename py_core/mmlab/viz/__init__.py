"""What a finished run shows, computing no physics: one payload module per scenario kind
(``mmlab.viz.base_dynamic`` ...) and their registry, backend-neutral scenes (:mod:`.scene`), the
meshcat exporter (:mod:`.meshcat`), view specs (:mod:`.views`) and the results chapter's tables
(:mod:`.results`)."""
