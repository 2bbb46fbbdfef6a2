"""Views: backend-neutral scenes, the meshcat exporter and the page widget payload."""
