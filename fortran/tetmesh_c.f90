! Raw Fortran interfaces of every C function of tetmesh.h, and the bind(C) struct types.
!
! Module tetmesh (tetmesh.f90) is the Fortran API built on these; use this module directly
! only to call a C function exactly as the header declares it (0-based options_info index,
! explicit capacities, nullable pointers as type(c_ptr)). tests/bindings checks that every
! TETMESH_API function of the header has a bind(C, name="...") here and that the struct
! layouts match the C ones.
module tetmesh_c
  use, intrinsic :: iso_c_binding
  implicit none
  private

  ! ---- structs: field for field the C layouts of tetmesh.h ----
  type, bind(C), public :: tetmesh_report
    integer(c_size_t) :: struct_size = 0  ! set by the wrapper to c_sizeof(report)
    real(c_double) :: initial_max_cost = 0, final_max_cost = 0
    real(c_double) :: initial_max_wcn = 0, final_max_wcn = 0
    integer(c_int64_t) :: flips_2_3 = 0, flips_3_2 = 0, flips_4_4 = 0
    integer(c_int64_t) :: edge_removals = 0
    integer(c_int64_t) :: boundary_flips = 0
    integer(c_int64_t) :: node_moves = 0
    integer(c_int) :: cycles_run = 0
    integer(c_int) :: stop_reason = 0
    real(c_double) :: seconds = 0
    real(c_double) :: initial_median_wcn = 0, final_median_wcn = 0
    real(c_double) :: initial_p80_wcn = 0, final_p80_wcn = 0
    real(c_double) :: initial_min_dihedral_deg = 0, final_min_dihedral_deg = 0
    integer(c_int64_t) :: distribution_flips = 0
    integer(c_int64_t) :: distribution_moves = 0
    integer(c_int) :: distribution_fallback = 0
    integer(c_int) :: last_improvement = 0
    integer(c_int64_t) :: node_move_flips = 0
    integer(c_int64_t) :: multi_face_removals = 0
    integer(c_int64_t) :: lookahead_flip_flips = 0
    integer(c_int64_t) :: lookahead_smooth_flips = 0
  end type tetmesh_report

  ! Filled by the library and handed to the progress callback.
  type, bind(C), public :: tetmesh_progress
    integer(c_size_t) :: struct_size
    type(c_ptr) :: stage  ! const char*: use tetmesh_c_string(info%stage)
    integer(c_int) :: cycle, cycles
    real(c_double) :: fraction
    real(c_double) :: max_cost
    integer(c_int64_t) :: flips, node_moves
    real(c_double) :: seconds
  end type tetmesh_progress

  type, bind(C), public :: tetmesh_quality_stats
    integer(c_size_t) :: struct_size = 0  ! set by the wrapper to c_sizeof(stats)
    integer(c_int64_t) :: node_count = 0, tet_count = 0
    real(c_double) :: wcn(7) = 0           ! min, p20, p40, median, p60, p80, max
    real(c_double) :: aspect_ratio(7) = 0  ! same order
    real(c_double) :: min_dihedral_deg = 0, max_dihedral_deg = 0
    real(c_double) :: max_cost = 0
    integer(c_int64_t) :: wcn_at_least_2 = 0
    integer(c_int64_t) :: inverted = 0
    integer(c_int64_t) :: reoriented = 0  ! 1: every tet was given negatively oriented
  end type tetmesh_quality_stats

  ! Filled by tetmesh_generate / tetmesh_generate_file (stage times 0 for stages not run).
  type, bind(C), public :: tetmesh_generate_report
    integer(c_size_t) :: struct_size = 0  ! set by the wrapper to c_sizeof(report)
    integer(c_int64_t) :: surface_nodes = 0, surface_triangles = 0
    integer(c_int64_t) :: recovered_by_flips = 0
    integer(c_int64_t) :: steiner_points = 0
    integer(c_int64_t) :: missing_after_insertion = 0
    integer(c_int64_t) :: recovered_with_steiner = 0
    integer(c_int64_t) :: interior_points = 0
    integer(c_int64_t) :: refinement_points = 0
    integer(c_int64_t) :: simply_partitioned_removed = 0
    integer(c_int64_t) :: nodes = 0, tets = 0
    real(c_double) :: max_wcn = 0, min_dihedral_deg = 0
    real(c_double) :: volume = 0
    real(c_double) :: optimize_initial_max_wcn = 0, optimize_final_max_wcn = 0
    integer(c_int64_t) :: optimize_flips = 0
    integer(c_int64_t) :: optimize_node_moves = 0
    integer(c_int32_t) :: optimize_cycles_run = 0
    integer(c_int32_t) :: optimize_stop_reason = 0
    real(c_double) :: seconds_check = 0, seconds_box = 0, seconds_tiling = 0
    real(c_double) :: seconds_boundary_nodes = 0
    real(c_double) :: seconds_recovery = 0, seconds_outside = 0, seconds_refinement = 0
    real(c_double) :: seconds_simply_partitioned = 0
    real(c_double) :: seconds_optimize = 0, seconds_tetgen = 0
    real(c_double) :: seconds = 0
    integer(c_int64_t) :: apex_points = 0
    real(c_double) :: seconds_apex_points = 0
    integer(c_int64_t) :: apex_moves = 0
    real(c_double) :: seconds_apex_moves = 0
  end type tetmesh_generate_report

  ! tetmesh_progress_fn: called on the calling thread; return non-zero to cancel.
  abstract interface
    function tetmesh_progress_callback(info, user_data) bind(C) result(cancel)
      import :: tetmesh_progress, c_ptr, c_int
      type(tetmesh_progress), intent(in) :: info
      type(c_ptr), value :: user_data
      integer(c_int) :: cancel
    end function tetmesh_progress_callback
  end interface
  public :: tetmesh_progress_callback

  ! tetmesh_log_fn: one log line; message is a const char* valid only during the call (copy it
  ! with tetmesh_c_string(message)). Called on the thread that runs tetmesh_optimize.
  abstract interface
    subroutine tetmesh_log_callback(level, message, user_data) bind(C)
      import :: c_int, c_ptr
      integer(c_int), value :: level
      type(c_ptr), value :: message
      type(c_ptr), value :: user_data
    end subroutine tetmesh_log_callback
  end interface
  public :: tetmesh_log_callback

  ! Distribution of L = |e| / h(midpoint) over the edges (tetmesh_size_conformity).
  type, bind(C), public :: tetmesh_ratio_stats
    integer(c_int64_t) :: edges = 0
    real(c_double) :: min = 0, q10 = 0, q25 = 0, median = 0, q75 = 0, q90 = 0, max = 0, mean = 0
    real(c_double) :: within = 0, too_short = 0, too_long = 0
  end type tetmesh_ratio_stats

  type, bind(C), public :: tetmesh_adapt_report
    integer(c_size_t) :: struct_size = 0  ! set by the wrapper to c_sizeof(report)
    integer(c_int64_t) :: splits = 0, boundary_splits = 0, collapses = 0, boundary_collapses = 0
    integer(c_int64_t) :: flips = 0, node_moves = 0
    integer(c_int) :: passes = 0
    integer(c_int) :: stop_reason = 0
    type(tetmesh_ratio_stats) :: before, after
    real(c_double) :: max_wcn_before = 0, max_wcn_after = 0
    integer(c_int64_t) :: inverted_after = 0
    integer(c_int64_t) :: nodes_before = 0, nodes_after = 0, tets_before = 0, tets_after = 0
    real(c_double) :: hausd = 0
    real(c_double) :: seconds = 0
  end type tetmesh_adapt_report

  ! tetmesh_size_fn: h(i) for the n points xyz(:, i); values must be finite and > 0.
  abstract interface
    subroutine tetmesh_size_callback(n, xyz, h, user_data) bind(C)
      import :: c_int64_t, c_double, c_ptr
      integer(c_int64_t), value :: n
      real(c_double), intent(in) :: xyz(3, n)
      real(c_double), intent(out) :: h(n)
      type(c_ptr), value :: user_data
    end subroutine tetmesh_size_callback
  end interface
  public :: tetmesh_size_callback

  public :: c_version, c_version_compatible, c_status_string, c_stop_reason_string
  public :: c_last_error, c_strlen
  public :: c_create, c_destroy, c_clone, c_set_index_base, c_get_index_base
  public :: c_set_log_callback, c_read, c_write, c_generate_tetgen
  public :: c_set_boundary, c_set_fixed_nodes
  public :: c_options_create, c_options_destroy, c_options_set_int, c_options_set_real
  public :: c_options_get_real, c_options_get_bounds, c_options_count, c_options_info
  public :: c_optimize, c_cost, c_tet_measure, c_quality, c_check
  public :: c_get_sizes, c_get_nodes, c_get_tets, c_get_boundary_sizes, c_get_boundary
  public :: c_get_fixed_node_count, c_get_fixed_nodes
  public :: c_sizing_create_uniform, c_sizing_create_surface, c_sizing_create_vdb
  public :: c_sizing_write_vdb, c_sizing_evaluate, c_sizing_destroy
  public :: c_adapt, c_get_node_origin, c_get_tet_origin, c_size_conformity
  public :: c_sizing_create_nodal, c_sizing_create_nodal_sol, c_sizing_create_callback
  public :: c_options_set_holes, c_options_set_regions, c_generate, c_generate_file
  public :: c_sizing_create_surface_file, c_surface_wcn_bound
  public :: c_create_flags, c_read_flags, c_set_nodes, c_displace
  public :: c_locator_create, c_locate, c_locator_destroy, c_transfer_nodal, c_transfer_cell
  integer(c_int), parameter, public :: TETMESH_ALLOW_INVERTED = 1
  integer(c_int), parameter, public :: TETMESH_INVERTED_LEFT = 2

  ! In the order of tetmesh.h. Nullable C pointers are type(c_ptr), value; required arrays
  ! are assumed-size; capacities (ABI 0.2) count items: nodes, tets, triangles, values.
  interface
    ! ---- version, status, errors ----
    function c_version() bind(C, name="tetmesh_version")
      import :: c_int
      integer(c_int) :: c_version
    end function
    function c_version_compatible(header_version) bind(C, name="tetmesh_version_compatible")
      import :: c_int
      integer(c_int), value :: header_version
      integer(c_int) :: c_version_compatible
    end function
    function c_status_string(status) bind(C, name="tetmesh_status_string")
      import :: c_int, c_ptr
      integer(c_int), value :: status
      type(c_ptr) :: c_status_string
    end function
    function c_stop_reason_string(reason) bind(C, name="tetmesh_stop_reason_string")
      import :: c_int, c_ptr
      integer(c_int), value :: reason
      type(c_ptr) :: c_stop_reason_string
    end function
    function c_last_error() bind(C, name="tetmesh_last_error")
      import :: c_ptr
      type(c_ptr) :: c_last_error
    end function
    ! The C library's strlen, to copy the library's strings.
    function c_strlen(s) bind(C, name="strlen")
      import :: c_ptr, c_size_t
      type(c_ptr), value :: s
      integer(c_size_t) :: c_strlen
    end function

    ! ---- handles ----
    function c_create(out, index_base, nnodes, xyz, ntets, tets, tet_refs) &
        bind(C, name="tetmesh_create")
      import :: c_ptr, c_int, c_int64_t, c_double, c_int32_t
      type(c_ptr), intent(out) :: out
      integer(c_int), value :: index_base
      integer(c_int64_t), value :: nnodes
      real(c_double), intent(in) :: xyz(*)
      integer(c_int64_t), value :: ntets
      integer(c_int32_t), intent(in) :: tets(*)
      type(c_ptr), value :: tet_refs
      integer(c_int) :: c_create
    end function
    subroutine c_destroy(mesh) bind(C, name="tetmesh_destroy")
      import :: c_ptr
      type(c_ptr), value :: mesh
    end subroutine
    function c_clone(mesh, out) bind(C, name="tetmesh_clone")
      import :: c_ptr, c_int
      type(c_ptr), value :: mesh
      type(c_ptr), intent(out) :: out
      integer(c_int) :: c_clone
    end function
    function c_set_index_base(mesh, index_base) bind(C, name="tetmesh_set_index_base")
      import :: c_ptr, c_int
      type(c_ptr), value :: mesh
      integer(c_int), value :: index_base
      integer(c_int) :: c_set_index_base
    end function
    function c_get_index_base(mesh, index_base) bind(C, name="tetmesh_get_index_base")
      import :: c_ptr, c_int
      type(c_ptr), value :: mesh
      integer(c_int), intent(out) :: index_base
      integer(c_int) :: c_get_index_base
    end function
    function c_set_log_callback(mesh, fn, user_data, max_level) &
        bind(C, name="tetmesh_set_log_callback")
      import :: c_ptr, c_funptr, c_int
      type(c_ptr), value :: mesh
      type(c_funptr), value :: fn
      type(c_ptr), value :: user_data
      integer(c_int), value :: max_level
      integer(c_int) :: c_set_log_callback
    end function

    ! ---- files ----
    function c_read(path, out) bind(C, name="tetmesh_read")
      import :: c_char, c_ptr, c_int
      character(kind=c_char), intent(in) :: path(*)
      type(c_ptr), intent(out) :: out
      integer(c_int) :: c_read
    end function
    function c_write(mesh, path) bind(C, name="tetmesh_write")
      import :: c_char, c_ptr, c_int
      type(c_ptr), value :: mesh
      character(kind=c_char), intent(in) :: path(*)
      integer(c_int) :: c_write
    end function
    function c_generate_tetgen(surface_path, switches, out) &
        bind(C, name="tetmesh_generate_tetgen")
      import :: c_char, c_ptr, c_int
      character(kind=c_char), intent(in) :: surface_path(*)
      character(kind=c_char), intent(in) :: switches(*)
      type(c_ptr), intent(out) :: out
      integer(c_int) :: c_generate_tetgen
    end function

    ! ---- constraints ----
    function c_set_boundary(mesh, ntri, tri, tags) bind(C, name="tetmesh_set_boundary")
      import :: c_ptr, c_int64_t, c_int32_t, c_int
      type(c_ptr), value :: mesh
      integer(c_int64_t), value :: ntri
      integer(c_int32_t), intent(in) :: tri(*)
      type(c_ptr), value :: tags
      integer(c_int) :: c_set_boundary
    end function
    function c_set_fixed_nodes(mesh, n, nodes) bind(C, name="tetmesh_set_fixed_nodes")
      import :: c_ptr, c_int64_t, c_int32_t, c_int
      type(c_ptr), value :: mesh
      integer(c_int64_t), value :: n
      integer(c_int32_t), intent(in) :: nodes(*)
      integer(c_int) :: c_set_fixed_nodes
    end function

    ! ---- options ----
    function c_options_create(out) bind(C, name="tetmesh_options_create")
      import :: c_ptr, c_int
      type(c_ptr), intent(out) :: out
      integer(c_int) :: c_options_create
    end function
    subroutine c_options_destroy(options) bind(C, name="tetmesh_options_destroy")
      import :: c_ptr
      type(c_ptr), value :: options
    end subroutine
    function c_options_set_int(options, key, value) bind(C, name="tetmesh_options_set_int")
      import :: c_ptr, c_char, c_int64_t, c_int
      type(c_ptr), value :: options
      character(kind=c_char), intent(in) :: key(*)
      integer(c_int64_t), value :: value
      integer(c_int) :: c_options_set_int
    end function
    function c_options_set_real(options, key, value) bind(C, name="tetmesh_options_set_real")
      import :: c_ptr, c_char, c_double, c_int
      type(c_ptr), value :: options
      character(kind=c_char), intent(in) :: key(*)
      real(c_double), value :: value
      integer(c_int) :: c_options_set_real
    end function
    function c_options_get_real(options, key, value) bind(C, name="tetmesh_options_get_real")
      import :: c_ptr, c_char, c_double, c_int
      type(c_ptr), value :: options
      character(kind=c_char), intent(in) :: key(*)
      real(c_double), intent(out) :: value
      integer(c_int) :: c_options_get_real
    end function
    function c_options_get_bounds(key, min_value, max_value, default_value) &
        bind(C, name="tetmesh_options_get_bounds")
      import :: c_char, c_double, c_int
      character(kind=c_char), intent(in) :: key(*)
      real(c_double), intent(out) :: min_value, max_value, default_value
      integer(c_int) :: c_options_get_bounds
    end function
    function c_options_count() bind(C, name="tetmesh_options_count")
      import :: c_int
      integer(c_int) :: c_options_count
    end function
    function c_options_info(index, key, doc, is_integer) bind(C, name="tetmesh_options_info")
      import :: c_int, c_ptr
      integer(c_int), value :: index  ! 0-based, as in C
      type(c_ptr), intent(out) :: key, doc
      integer(c_int), intent(out) :: is_integer
      integer(c_int) :: c_options_info
    end function

    ! ---- optimization ----
    function c_optimize(mesh, options, report, progress, user_data) &
        bind(C, name="tetmesh_optimize")
      import :: c_ptr, c_funptr, c_int
      type(c_ptr), value :: mesh, options, report
      type(c_funptr), value :: progress
      type(c_ptr), value :: user_data
      integer(c_int) :: c_optimize
    end function

    ! ---- quality ----
    function c_cost(mesh, capacity, per_tet, max_cost) bind(C, name="tetmesh_cost")
      import :: c_ptr, c_int64_t, c_double, c_int
      type(c_ptr), value :: mesh
      integer(c_int64_t), value :: capacity  ! in tets; ignored when per_tet is NULL
      type(c_ptr), value :: per_tet
      real(c_double), intent(out) :: max_cost
      integer(c_int) :: c_cost
    end function
    function c_tet_measure(mesh, measure, capacity, per_tet) bind(C, name="tetmesh_tet_measure")
      import :: c_ptr, c_int, c_int64_t, c_double
      type(c_ptr), value :: mesh
      integer(c_int), value :: measure
      integer(c_int64_t), value :: capacity  ! in tets
      real(c_double), intent(inout) :: per_tet(*)
      integer(c_int) :: c_tet_measure
    end function
    function c_quality(mesh, stats) bind(C, name="tetmesh_quality")
      import :: c_ptr, tetmesh_quality_stats, c_int
      type(c_ptr), value :: mesh
      type(tetmesh_quality_stats), intent(inout) :: stats
      integer(c_int) :: c_quality
    end function
    function c_check(mesh, bad_tet) bind(C, name="tetmesh_check")
      import :: c_ptr, c_int64_t, c_int
      type(c_ptr), value :: mesh
      integer(c_int64_t), intent(out) :: bad_tet
      integer(c_int) :: c_check
    end function

    ! ---- arrays back ----
    function c_get_sizes(mesh, nnodes, ntets) bind(C, name="tetmesh_get_sizes")
      import :: c_ptr, c_int64_t, c_int
      type(c_ptr), value :: mesh
      integer(c_int64_t), intent(out) :: nnodes, ntets
      integer(c_int) :: c_get_sizes
    end function
    function c_get_nodes(mesh, capacity, xyz) bind(C, name="tetmesh_get_nodes")
      import :: c_ptr, c_int64_t, c_double, c_int
      type(c_ptr), value :: mesh
      integer(c_int64_t), value :: capacity  ! in nodes; xyz holds 3 * capacity
      real(c_double), intent(inout) :: xyz(*)
      integer(c_int) :: c_get_nodes
    end function
    function c_get_tets(mesh, capacity, tets, refs) bind(C, name="tetmesh_get_tets")
      import :: c_ptr, c_int64_t, c_int32_t, c_int
      type(c_ptr), value :: mesh
      integer(c_int64_t), value :: capacity  ! in tets
      integer(c_int32_t), intent(inout) :: tets(*)
      type(c_ptr), value :: refs
      integer(c_int) :: c_get_tets
    end function
    function c_get_boundary_sizes(mesh, ntri) bind(C, name="tetmesh_get_boundary_sizes")
      import :: c_ptr, c_int64_t, c_int
      type(c_ptr), value :: mesh
      integer(c_int64_t), intent(out) :: ntri
      integer(c_int) :: c_get_boundary_sizes
    end function
    function c_get_boundary(mesh, capacity, tris, tags) bind(C, name="tetmesh_get_boundary")
      import :: c_ptr, c_int64_t, c_int32_t, c_int
      type(c_ptr), value :: mesh
      integer(c_int64_t), value :: capacity  ! in triangles
      integer(c_int32_t), intent(inout) :: tris(*)
      type(c_ptr), value :: tags
      integer(c_int) :: c_get_boundary
    end function
    function c_get_fixed_node_count(mesh, n) bind(C, name="tetmesh_get_fixed_node_count")
      import :: c_ptr, c_int64_t, c_int
      type(c_ptr), value :: mesh
      integer(c_int64_t), intent(out) :: n
      integer(c_int) :: c_get_fixed_node_count
    end function
    function c_get_fixed_nodes(mesh, capacity, nodes) bind(C, name="tetmesh_get_fixed_nodes")
      import :: c_ptr, c_int64_t, c_int32_t, c_int
      type(c_ptr), value :: mesh
      integer(c_int64_t), value :: capacity  ! in nodes
      integer(c_int32_t), intent(inout) :: nodes(*)
      integer(c_int) :: c_get_fixed_nodes
    end function

    ! ---- sizing fields (params: a nullable option set) ----
    function c_sizing_create_uniform(h, params, out) bind(C, name="tetmesh_sizing_create_uniform")
      import :: c_ptr, c_double, c_int
      real(c_double), value :: h
      type(c_ptr), value :: params
      type(c_ptr), intent(out) :: out
      integer(c_int) :: c_sizing_create_uniform
    end function
    function c_sizing_create_surface(index_base, nnodes, xyz, ntri, tri, params, out) &
        bind(C, name="tetmesh_sizing_create_surface")
      import :: c_ptr, c_int, c_int64_t, c_double, c_int32_t
      integer(c_int), value :: index_base
      integer(c_int64_t), value :: nnodes
      real(c_double), intent(in) :: xyz(*)
      integer(c_int64_t), value :: ntri
      integer(c_int32_t), intent(in) :: tri(*)
      type(c_ptr), value :: params
      type(c_ptr), intent(out) :: out
      integer(c_int) :: c_sizing_create_surface
    end function
    function c_sizing_create_vdb(path, params, out) bind(C, name="tetmesh_sizing_create_vdb")
      import :: c_ptr, c_char, c_int
      character(kind=c_char), intent(in) :: path(*)
      type(c_ptr), value :: params
      type(c_ptr), intent(out) :: out
      integer(c_int) :: c_sizing_create_vdb
    end function
    function c_sizing_write_vdb(sizing, path) bind(C, name="tetmesh_sizing_write_vdb")
      import :: c_ptr, c_char, c_int
      type(c_ptr), value :: sizing
      character(kind=c_char), intent(in) :: path(*)
      integer(c_int) :: c_sizing_write_vdb
    end function
    function c_sizing_evaluate(sizing, n, xyz, h) bind(C, name="tetmesh_sizing_evaluate")
      import :: c_ptr, c_int64_t, c_double, c_int
      type(c_ptr), value :: sizing
      integer(c_int64_t), value :: n
      real(c_double), intent(in) :: xyz(*)
      real(c_double), intent(inout) :: h(*)
      integer(c_int) :: c_sizing_evaluate
    end function
    subroutine c_sizing_destroy(sizing) bind(C, name="tetmesh_sizing_destroy")
      import :: c_ptr
      type(c_ptr), value :: sizing
    end subroutine

    ! ---- adaptation to a sizing field ----
    function c_adapt(in, sizing, options, report, progress, user_data, out) &
        bind(C, name="tetmesh_adapt")
      import :: c_ptr, c_funptr, c_int
      type(c_ptr), value :: in, sizing, options, report
      type(c_funptr), value :: progress
      type(c_ptr), value :: user_data
      type(c_ptr), intent(out) :: out
      integer(c_int) :: c_adapt
    end function
    function c_get_node_origin(mesh, capacity, origin) bind(C, name="tetmesh_get_node_origin")
      import :: c_ptr, c_int64_t, c_int
      type(c_ptr), value :: mesh
      integer(c_int64_t), value :: capacity
      integer(c_int64_t), intent(inout) :: origin(*)
      integer(c_int) :: c_get_node_origin
    end function
    function c_get_tet_origin(mesh, capacity, origin) bind(C, name="tetmesh_get_tet_origin")
      import :: c_ptr, c_int64_t, c_int
      type(c_ptr), value :: mesh
      integer(c_int64_t), value :: capacity
      integer(c_int64_t), intent(inout) :: origin(*)
      integer(c_int) :: c_get_tet_origin
    end function
    function c_size_conformity(mesh, sizing, stats) bind(C, name="tetmesh_size_conformity")
      import :: c_ptr, tetmesh_ratio_stats, c_int
      type(c_ptr), value :: mesh, sizing
      type(tetmesh_ratio_stats), intent(inout) :: stats
      integer(c_int) :: c_size_conformity
    end function
    function c_sizing_create_nodal(mesh, n, h, params, out) &
        bind(C, name="tetmesh_sizing_create_nodal")
      import :: c_ptr, c_int64_t, c_double, c_int
      type(c_ptr), value :: mesh
      integer(c_int64_t), value :: n
      real(c_double), intent(in) :: h(*)
      type(c_ptr), value :: params
      type(c_ptr), intent(out) :: out
      integer(c_int) :: c_sizing_create_nodal
    end function
    function c_sizing_create_nodal_sol(mesh, path, params, out) &
        bind(C, name="tetmesh_sizing_create_nodal_sol")
      import :: c_ptr, c_char, c_int
      type(c_ptr), value :: mesh
      character(kind=c_char), intent(in) :: path(*)
      type(c_ptr), value :: params
      type(c_ptr), intent(out) :: out
      integer(c_int) :: c_sizing_create_nodal_sol
    end function
    function c_sizing_create_callback(fn, user_data, params, out) &
        bind(C, name="tetmesh_sizing_create_callback")
      import :: c_ptr, c_funptr, c_int
      type(c_funptr), value :: fn
      type(c_ptr), value :: user_data, params
      type(c_ptr), intent(out) :: out
      integer(c_int) :: c_sizing_create_callback
    end function

    ! ---- mesh generation from a closed surface ----
    function c_options_set_holes(options, n, xyz) bind(C, name="tetmesh_options_set_holes")
      import :: c_ptr, c_int64_t, c_double, c_int
      type(c_ptr), value :: options
      integer(c_int64_t), value :: n
      real(c_double), intent(in) :: xyz(*)
      integer(c_int) :: c_options_set_holes
    end function
    function c_options_set_regions(options, n, xyz, refs) &
        bind(C, name="tetmesh_options_set_regions")
      import :: c_ptr, c_int64_t, c_double, c_int32_t, c_int
      type(c_ptr), value :: options
      integer(c_int64_t), value :: n
      real(c_double), intent(in) :: xyz(*)
      integer(c_int32_t), intent(in) :: refs(*)
      integer(c_int) :: c_options_set_regions
    end function
    function c_generate(index_base, nv, xyz, ntri, tri, tri_tags, sizing, options, report, &
                        progress, user_data, out) bind(C, name="tetmesh_generate")
      import :: c_ptr, c_funptr, c_int, c_int64_t, c_double, c_int32_t
      integer(c_int), value :: index_base
      integer(c_int64_t), value :: nv
      real(c_double), intent(in) :: xyz(*)
      integer(c_int64_t), value :: ntri
      integer(c_int32_t), intent(in) :: tri(*)
      type(c_ptr), value :: tri_tags, sizing, options, report
      type(c_funptr), value :: progress
      type(c_ptr), value :: user_data
      type(c_ptr), intent(out) :: out
      integer(c_int) :: c_generate
    end function
    function c_generate_file(surface_path, tags_path, sizing, options, report, progress, &
                             user_data, out) bind(C, name="tetmesh_generate_file")
      import :: c_ptr, c_funptr, c_char, c_int
      character(kind=c_char), intent(in) :: surface_path(*)
      type(c_ptr), value :: tags_path  ! nullable const char*
      type(c_ptr), value :: sizing, options, report
      type(c_funptr), value :: progress
      type(c_ptr), value :: user_data
      type(c_ptr), intent(out) :: out
      integer(c_int) :: c_generate_file
    end function
    function c_sizing_create_surface_file(surface_path, params, out) &
        bind(C, name="tetmesh_sizing_create_surface_file")
      import :: c_ptr, c_char, c_int
      character(kind=c_char), intent(in) :: surface_path(*)
      type(c_ptr), value :: params
      type(c_ptr), intent(out) :: out
      integer(c_int) :: c_sizing_create_surface_file
    end function
    function c_surface_wcn_bound(index_base, nv, xyz, ntri, tri, bound, worst_triangle) &
        bind(C, name="tetmesh_surface_wcn_bound")
      import :: c_int, c_int64_t, c_double, c_int32_t
      integer(c_int), value :: index_base
      integer(c_int64_t), value :: nv
      real(c_double), intent(in) :: xyz(*)
      integer(c_int64_t), value :: ntri
      integer(c_int32_t), intent(in) :: tri(*)
      real(c_double), intent(out) :: bound
      integer(c_int64_t), intent(out) :: worst_triangle
      integer(c_int) :: c_surface_wcn_bound
    end function

    ! ---- moving nodes, tangled meshes, point location, field transfer ----
    function c_create_flags(out, index_base, nnodes, xyz, ntets, tets, tet_refs, flags) &
        bind(C, name="tetmesh_create_flags")
      import :: c_ptr, c_int, c_int64_t, c_double, c_int32_t
      type(c_ptr), intent(out) :: out
      integer(c_int), value :: index_base
      integer(c_int64_t), value :: nnodes
      real(c_double), intent(in) :: xyz(*)
      integer(c_int64_t), value :: ntets
      integer(c_int32_t), intent(in) :: tets(*)
      type(c_ptr), value :: tet_refs
      integer(c_int), value :: flags
      integer(c_int) :: c_create_flags
    end function
    function c_read_flags(path, flags, out) bind(C, name="tetmesh_read_flags")
      import :: c_ptr, c_char, c_int
      character(kind=c_char), intent(in) :: path(*)
      integer(c_int), value :: flags
      type(c_ptr), intent(out) :: out
      integer(c_int) :: c_read_flags
    end function
    function c_set_nodes(mesh, nnodes, xyz) bind(C, name="tetmesh_set_nodes")
      import :: c_ptr, c_int64_t, c_double, c_int
      type(c_ptr), value :: mesh
      integer(c_int64_t), value :: nnodes
      real(c_double), intent(in) :: xyz(*)
      integer(c_int) :: c_set_nodes
    end function
    function c_displace(mesh, nnodes, disp, options, achieved) bind(C, name="tetmesh_displace")
      import :: c_ptr, c_int64_t, c_double, c_int
      type(c_ptr), value :: mesh
      integer(c_int64_t), value :: nnodes
      real(c_double), intent(in) :: disp(*)
      type(c_ptr), value :: options
      real(c_double), intent(out) :: achieved
      integer(c_int) :: c_displace
    end function
    function c_locator_create(mesh, out) bind(C, name="tetmesh_locator_create")
      import :: c_ptr, c_int
      type(c_ptr), value :: mesh
      type(c_ptr), intent(out) :: out
      integer(c_int) :: c_locator_create
    end function
    function c_locate(locator, n, xyz, tet, bary, distance) bind(C, name="tetmesh_locate")
      import :: c_ptr, c_int64_t, c_double, c_int32_t, c_int
      type(c_ptr), value :: locator
      integer(c_int64_t), value :: n
      real(c_double), intent(in) :: xyz(*)
      integer(c_int32_t), intent(inout) :: tet(*)
      type(c_ptr), value :: bary      ! double[4n] or NULL
      type(c_ptr), value :: distance  ! double[n] or NULL
      integer(c_int) :: c_locate
    end function
    subroutine c_locator_destroy(locator) bind(C, name="tetmesh_locator_destroy")
      import :: c_ptr
      type(c_ptr), value :: locator
    end subroutine
    function c_transfer_nodal(from, to, ncomp, src_count, src, dst_capacity, dst, n_outside) &
        bind(C, name="tetmesh_transfer_nodal")
      import :: c_ptr, c_int, c_int64_t, c_double
      type(c_ptr), value :: from, to
      integer(c_int), value :: ncomp
      integer(c_int64_t), value :: src_count
      real(c_double), intent(in) :: src(*)
      integer(c_int64_t), value :: dst_capacity
      real(c_double), intent(inout) :: dst(*)
      integer(c_int64_t), intent(out) :: n_outside
      integer(c_int) :: c_transfer_nodal
    end function
    function c_transfer_cell(from, to, ncomp, src_count, src, dst_capacity, dst) &
        bind(C, name="tetmesh_transfer_cell")
      import :: c_ptr, c_int, c_int64_t, c_double
      type(c_ptr), value :: from, to
      integer(c_int), value :: ncomp
      integer(c_int64_t), value :: src_count
      real(c_double), intent(in) :: src(*)
      integer(c_int64_t), value :: dst_capacity
      real(c_double), intent(inout) :: dst(*)
      integer(c_int) :: c_transfer_cell
    end function
  end interface

end module tetmesh_c
