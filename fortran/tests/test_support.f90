! What the Fortran tests share: meshes built in the test, so that no data file is needed.
module tetmesh_test_support
  use, intrinsic :: iso_c_binding, only: c_double, c_int32_t
  implicit none
  private
  public :: unit_cube

contains

  ! The unit cube's 8 corners and its 6 Kuhn tets (0 -> 7 along each axis order), 1-based,
  ! each oriented positively.
  subroutine unit_cube(xyz, tets)
    real(c_double), intent(out) :: xyz(3, 8)
    integer(c_int32_t), intent(out) :: tets(4, 6)
    integer, parameter :: order(3, 6) = reshape([1, 2, 3, 1, 3, 2, 2, 1, 3, 2, 3, 1, 3, 1, 2, &
                                                 3, 2, 1], [3, 6])
    integer :: corner, t, k, bits
    real(c_double) :: a(3), b(3), c(3), det
    integer(c_int32_t) :: swap

    do corner = 0, 7
      xyz(:, corner + 1) = [real(iand(corner, 1), c_double), real(iand(corner / 2, 1), c_double), &
                            real(iand(corner / 4, 1), c_double)]
    end do
    do t = 1, 6
      bits = 0
      tets(1, t) = 1
      do k = 1, 3
        bits = bits + 2**(order(k, t) - 1)
        tets(k + 1, t) = int(bits + 1, c_int32_t)
      end do
      a = xyz(:, tets(2, t)) - xyz(:, tets(1, t))
      b = xyz(:, tets(3, t)) - xyz(:, tets(1, t))
      c = xyz(:, tets(4, t)) - xyz(:, tets(1, t))
      det = a(1) * (b(2) * c(3) - b(3) * c(2)) - a(2) * (b(1) * c(3) - b(3) * c(1)) + &
            a(3) * (b(1) * c(2) - b(2) * c(1))
      if (det < 0) then
        swap = tets(3, t)
        tets(3, t) = tets(4, t)
        tets(4, t) = swap
      end if
    end do
  end subroutine unit_cube

end module tetmesh_test_support
