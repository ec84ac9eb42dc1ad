name: Entwurf für Prüfstand
