# sources of core/generation
